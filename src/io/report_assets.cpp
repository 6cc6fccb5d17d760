// The report page's stylesheet and its one script, as the page embeds them.

#include "report_assets.hpp"

namespace airsusp::io {

namespace {

constexpr const char* kStyle = R"(
:root { --ink: #1d232b; --muted: #5b6672; --rule: #d5dbe1; --head: #eef2f6;
        --warn-bg: #fff4d6; --warn-ink: #7a5200; --bad-bg: #fde2e1; --bad-ink: #9b1c1c;
        --good-ink: #1e6b33; }
* { box-sizing: border-box; }
body { margin: 0 auto; max-width: 1200px; padding: 24px 28px 48px; color: var(--ink);
       font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       background: #fff; }
h1 { font-size: 26px; margin: 0 0 6px; }
h2 { font-size: 20px; margin: 36px 0 4px; padding-top: 12px; border-top: 2px solid var(--rule); }
p { margin: 6px 0; }
.note, .description, footer { color: var(--muted); }
nav ul { margin: 8px 0 0; padding: 0; list-style: none; display: flex; flex-wrap: wrap;
         gap: 4px 22px; }
code { font: 13px/1.3 ui-monospace, "DejaVu Sans Mono", monospace; }
table { border-collapse: collapse; margin: 12px 0; min-width: 720px; }
th, td { border: 1px solid var(--rule); padding: 5px 10px; text-align: left; vertical-align: top; }
thead th { background: var(--head); }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.better { color: var(--good-ink); }
td.worse { color: var(--bad-ink); }
td.status-not-ok { background: var(--warn-bg); color: var(--warn-ink); font-weight: 600; }
td.status-unexpected { background: var(--bad-bg); color: var(--bad-ink); font-weight: 700; }
ul.notes { margin: 6px 0; padding-left: 20px; }
span.warning { color: var(--warn-ink); font-weight: 600; }
.figures { display: grid; grid-template-columns: repeat(auto-fill, minmax(520px, 1fr));
           gap: 18px; margin-top: 14px; }
figure { margin: 0; border: 1px solid var(--rule); border-radius: 4px; padding: 8px; }
figure img, figure .plot > svg { display: block; width: 100%; height: auto; }
figure .plot > svg[data-x-zoom] { cursor: crosshair; }
p.csv a { margin-right: 10px; }
figcaption { margin-top: 6px; font-size: 14px; }
figcaption code { color: var(--muted); display: block; }
footer { margin-top: 40px; font-size: 13px; }
)";

/// The page's one script: counts the figures shown, and gives each embedded figure with
/// render_figures' axes a read-out of the nearest samples and an x zoom (report_html.hpp).
constexpr const char* kScript = R"js(
(function () {
  'use strict';
  var NS = 'http://www.w3.org/2000/svg';
  function numbers(text) { return (text || '').split(' ').map(Number); }
  function element(name, attributes, parent) {
    var e = document.createElementNS(NS, name);
    for (var k in attributes) e.setAttribute(k, attributes[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function shown(v) { return Math.abs(v) >= 1e4 || (v !== 0 && Math.abs(v) < 1e-3) ? v.toExponential(3) : String(Number(v.toPrecision(4))); }

  // Points of a gnuplot path ("M x,y L x,y ..."), in SVG user units.
  function pathPoints(d, out) {
    var re = /[ML]\s*(-?[\d.]+),(-?[\d.]+)/g, m;
    while ((m = re.exec(d)) !== null) out.push([Number(m[1]), Number(m[2])]);
  }

  function Plot(svg, index) {
    var xr = numbers(svg.dataset.xRange), yr = numbers(svg.dataset.yRange);
    var box = numbers(svg.dataset.plotArea);
    var left = box[0], top = box[1], right = box[2], bottom = box[3];
    var logX = svg.dataset.xLog === '1', zoomable = svg.dataset.xZoom === '1';
    var f = logX ? Math.log10 : function (v) { return v; };
    var g = logX ? function (v) { return Math.pow(10, v); } : function (v) { return v; };
    var view = [left, right];  // the part of the drawn x range shown, in user units
    var canvas = svg.querySelector('g') || svg;
    function dataX(px) { return g(f(xr[0]) + (px - left) / (right - left) * (f(xr[1]) - f(xr[0]))); }
    function dataY(py) { return yr[0] + (bottom - py) / (bottom - top) * (yr[1] - yr[0]); }
    function drawnX(px) { return view[0] + (px - left) / (right - left) * (view[1] - view[0]); }
    function shownX(ux) { return left + (ux - view[0]) / (view[1] - view[0]) * (right - left); }

    // The curves: gnuplot's groups "gnuplot_plot_<n>" (the copies of an opaque key end "-2").
    var curves = [];
    var groups = svg.querySelectorAll('g[id]');
    for (var i = 0; i < groups.length; ++i) {
      if (!/gnuplot_plot_\d+$/.test(groups[i].id)) continue;
      var points = [], colour = null;
      var paths = groups[i].querySelectorAll('path');
      for (var p = 0; p < paths.length; ++p) {
        var own = [];
        pathPoints(paths[p].getAttribute('d') || '', own);
        if (own.length === 2 && own[0][1] === own[1][1]) continue;  // a key's sample line
        points = points.concat(own);
        colour = colour || paths[p].getAttribute('stroke');
        paths[p].setAttribute('vector-effect', 'non-scaling-stroke');
      }
      var title = groups[i].querySelector('title');
      points.sort(function (a, b) { return a[0] - b[0]; });
      curves.push({group: groups[i], points: points, colour: colour || 'black',
                   name: title ? title.textContent : ''});
    }

    // Zoomed curves are clipped to the plot box.
    var clipId = 'airsusp-zoom-clip-' + index;
    var defs = element('defs', {}, canvas);
    element('rect', {x: left, y: top, width: right - left, height: bottom - top},
            element('clipPath', {id: clipId}, defs));
    var moving = [];
    curves.forEach(function (c) {
      var clip = element('g', {'clip-path': 'url(#' + clipId + ')'});
      c.group.parentNode.insertBefore(clip, c.group);
      var inner = element('g', {}, clip);
      inner.appendChild(c.group);
      moving.push(inner);
    });
    var markers = Array.prototype.slice.call(svg.querySelectorAll('g.x-marker'));

    // gnuplot's x tics and vertical grid lines, replaced by ours while zoomed.
    var xTics = [];
    var all = svg.querySelectorAll('path');
    for (var k = 0; k < all.length; ++k) {
      var m = /^M([\d.]+),([\d.]+) L([\d.]+),/.exec(all[k].getAttribute('d') || '');
      if (!m || m[1] !== m[3]) continue;
      if (all[k].getAttribute('class') === 'gridline') {
        xTics.push(all[k]);
      } else if (Math.abs(Number(m[2]) - bottom) < 0.5 && all[k].parentNode !== canvas) {
        xTics.push(all[k].parentNode);
      }
    }
    var axis = element('g', {'class': 'zoom-axis'}, canvas);

    var readout = element('g', {'class': 'readout', visibility: 'hidden',
                                'pointer-events': 'none'}, canvas);
    var hair = element('path', {stroke: '#555', 'stroke-width': 1, fill: 'none'}, readout);
    var panel = element('rect', {fill: 'white', 'fill-opacity': 0.92, stroke: '#888', rx: 3},
                        readout);
    var lines = element('text', {'font-family': 'sans', 'font-size': 13}, readout);

    function niceStep(span) {
      var raw = span / 8, p10 = Math.pow(10, Math.floor(Math.log10(raw)));
      var n = raw / p10;
      return (n < 1.5 ? 1 : n < 3.5 ? 2 : n < 7.5 ? 5 : 10) * p10;
    }
    function redraw() {
      var k = (right - left) / (view[1] - view[0]), tx = left - view[0] * k;
      var zoomed = view[0] > left || view[1] < right;
      moving.forEach(function (m) { m.setAttribute('transform', zoomed ? 'matrix(' + k + ',0,0,1,' + tx + ',0)' : ''); });
      markers.forEach(function (m) {
        var x = Number(m.querySelector('path').getAttribute('d').split(/[M,]/)[1]);
        var at = shownX(x);
        m.setAttribute('transform', 'translate(' + (at - x) + ',0)');
        m.setAttribute('visibility', at < left - 0.5 || at > right + 0.5 ? 'hidden' : 'visible');
      });
      xTics.forEach(function (t) { t.setAttribute('visibility', zoomed ? 'hidden' : 'visible'); });
      while (axis.firstChild) axis.removeChild(axis.firstChild);
      if (!zoomed) return;
      var from = dataX(view[0]), to = dataX(view[1]), step = niceStep(to - from);
      var digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
      for (var v = Math.ceil(from / step) * step; v <= to + step * 1e-9; v += step) {
        var px = shownX(left + (v - xr[0]) / (xr[1] - xr[0]) * (right - left));
        element('path', {d: 'M' + px + ',' + top + ' L' + px + ',' + bottom, stroke: '#ddd',
                         'stroke-dasharray': '2,4', fill: 'none'}, axis);
        element('path', {d: 'M' + px + ',' + bottom + ' L' + px + ',' + (bottom - 9),
                         stroke: 'black', fill: 'none'}, axis);
        element('text', {x: px, y: bottom + 22, 'text-anchor': 'middle', 'font-family': 'sans',
                         'font-size': 13}, axis).textContent = v.toFixed(digits);
      }
    }

    function userPoint(event) {
      var pt = svg.createSVGPoint();
      pt.x = event.clientX;
      pt.y = event.clientY;
      return pt.matrixTransform(svg.getScreenCTM().inverse());
    }
    function inside(u) { return u.x >= left && u.x <= right && u.y >= top && u.y <= bottom; }

    function showReadout(u) {
      var ux = drawnX(u.x), rows = [];
      var best = null;
      curves.forEach(function (c) {
        if (c.points.length === 0) return;
        var lo = 0, hi = c.points.length - 1;
        while (hi - lo > 1) {
          var mid = (lo + hi) >> 1;
          if (c.points[mid][0] < ux) lo = mid; else hi = mid;
        }
        var q = Math.abs(c.points[lo][0] - ux) <= Math.abs(c.points[hi][0] - ux) ? c.points[lo] : c.points[hi];
        if (best === null) best = q;
        rows.push([c.colour, c.name + ': ' + shown(dataY(q[1])) + ' ' + (svg.dataset.yUnit || '')]);
      });
      if (best === null) return;
      var hx = shownX(best[0]);
      hair.setAttribute('d', 'M' + hx + ',' + top + ' L' + hx + ',' + bottom);
      rows.unshift(['black', (svg.dataset.xLabel || 'x').replace(/\s*\[.*\]$/, '') + ' ' +
                    shown(dataX(best[0])) + ' ' + (svg.dataset.xUnit || '')]);
      while (lines.firstChild) lines.removeChild(lines.firstChild);
      var x0 = u.x < (left + right) / 2 ? right - 250 : left + 10;
      rows.forEach(function (r, n) {
        var span = element('tspan', {x: x0 + 8, y: top + 22 + 17 * n, fill: r[0]}, lines);
        span.textContent = r[1];
      });
      panel.setAttribute('x', x0);
      panel.setAttribute('y', top + 6);
      panel.setAttribute('width', 240);
      panel.setAttribute('height', 17 * rows.length + 8);
      readout.setAttribute('visibility', 'visible');
      svg.dataset.readout = rows.map(function (r) { return r[1]; }).join('; ');
    }

    var drag = null;
    svg.addEventListener('mousemove', function (event) {
      var u = userPoint(event);
      if (drag !== null) {
        var shift = (drag - u.x) * (view[1] - view[0]) / (right - left);
        shift = Math.max(left - view[0], Math.min(right - view[1], shift));
        view = [view[0] + shift, view[1] + shift];
        drag = u.x;
        redraw();
      }
      if (inside(u)) showReadout(u); else readout.setAttribute('visibility', 'hidden');
    });
    svg.addEventListener('mouseleave', function () {
      drag = null;
      readout.setAttribute('visibility', 'hidden');
    });
    if (!zoomable) return;
    svg.addEventListener('wheel', function (event) {
      var u = userPoint(event);
      if (!inside(u)) return;
      event.preventDefault();
      var at = drawnX(u.x), factor = event.deltaY > 0 ? 1.25 : 0.8;
      var width = Math.max((right - left) / 1000, Math.min(right - left, (view[1] - view[0]) * factor));
      var from = at - (u.x - left) / (right - left) * width;
      from = Math.max(left, Math.min(right - width, from));
      view = [from, from + width];
      redraw();
      showReadout(u);
      svg.dataset.xView = shown(dataX(view[0])) + ' ' + shown(dataX(view[1]));
    }, {passive: false});
    svg.addEventListener('mousedown', function (event) {
      if (inside(userPoint(event))) { drag = userPoint(event).x; event.preventDefault(); }
    });
    svg.addEventListener('mouseup', function () { drag = null; });
    svg.addEventListener('dblclick', function () {
      view = [left, right];
      redraw();
      delete svg.dataset.xView;
    });
  }

  window.addEventListener('load', function () {
    var svgs = document.querySelectorAll('figure .plot > svg');
    var images = document.getElementsByTagName('img');
    var rendered = 0;
    for (var i = 0; i < svgs.length; ++i) {
      var b = svgs[i].getBBox();
      if (b.width > 0 && b.height > 0) ++rendered;
      if (svgs[i].dataset.plotArea) Plot(svgs[i], i);
    }
    for (var j = 0; j < images.length; ++j) {
      if (images[j].complete && images[j].naturalWidth > 0) ++rendered;
    }
    var count = rendered + '/' + (svgs.length + images.length);
    document.body.dataset.figuresLoaded = count;
    var line = document.getElementById('figures-loaded');
    if (line) line.textContent = 'Figures shown: ' + count + '.';
  });
})();
)js";

}  // namespace

const char* report_style() { return kStyle; }
const char* report_script() { return kScript; }

}  // namespace airsusp::io
