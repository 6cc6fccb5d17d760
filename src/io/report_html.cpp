#include "airsusp/io/report_html.hpp"

#include <fmt/format.h>

#include <cstddef>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/metrics/run_metrics.hpp"

namespace airsusp::io {

namespace {

/// The bytes of a relative URL path: unreserved characters and '/' as they are, every
/// other byte as %XX, so a file name can neither end the attribute nor start a scheme,
/// query or fragment.
std::string url_path_encoded(const std::string& path) {
  std::string out;
  for (const char c : path) {
    const auto byte = static_cast<unsigned char>(c);
    const bool unreserved = (byte >= 'A' && byte <= 'Z') || (byte >= 'a' && byte <= 'z') ||
                            (byte >= '0' && byte <= '9') || byte == '-' || byte == '.' ||
                            byte == '_' || byte == '~' || byte == '/';
    if (unreserved) {
      out += c;
    } else {
      out += fmt::format("%{:02X}", static_cast<unsigned>(byte));
    }
  }
  return out;
}

/// A value for an id attribute: letters, digits, '-', '_' and '.', others as '-'.
std::string id_of(const std::string& text) {
  std::string out = "test-";
  for (const char c : text) {
    const bool kept = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.';
    out += kept ? c : '-';
  }
  return out;
}

/// `escaped` (HTML already) with each "^<power>" (up to a space, ',', ';' or ')') as
/// <sup>power</sup>: "m/s^1.75" reads m/s¹·⁷⁵.
std::string with_superscripts(const std::string& escaped) {
  std::string out;
  for (std::size_t i = 0; i < escaped.size(); ++i) {
    if (escaped[i] != '^' || i + 1 == escaped.size() || escaped[i + 1] == ' ') {
      out += escaped[i];
      continue;
    }
    std::size_t end = i + 1;
    while (end < escaped.size() && std::string(" ,;)&<").find(escaped[end]) == std::string::npos) {
      ++end;
    }
    out += "<sup>" + escaped.substr(i + 1, end - i - 1) + "</sup>";
    i = end - 1;
  }
  return out;
}

/// `text` with the character references of html_escaped turned back into characters.
std::string html_unescaped(std::string text) {
  for (const auto& [reference, c] : std::initializer_list<std::pair<const char*, const char*>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}}) {
    const std::string r = reference;
    for (auto at = text.find(r); at != std::string::npos; at = text.find(r, at + 1)) {
      text.replace(at, r.size(), c);
    }
  }
  return text;
}

/// gnuplot's SVG as an element of the page: the XML and namespace declarations dropped, every id and every
/// reference to one ("#id" in href and url()) prefixed by `prefix`; an id that gnuplot
/// repeats (the curves' groups again in an opaque key) gets "-2", "-3", ... as well.
std::string embedded_svg(const std::string& svg, const std::string& prefix) {
  const auto begin = svg.find("<svg");
  const auto close = svg.rfind("</svg>");
  if (begin == std::string::npos || close == std::string::npos || close < begin) return "";
  std::string text = svg.substr(begin, close + 6 - begin);
  // In HTML the parser puts <svg> in its namespace: the declarations (URLs) can go.
  for (const char* declaration : {"xmlns=\"http://www.w3.org/2000/svg\"",
                                  "xmlns:xlink=\"http://www.w3.org/1999/xlink\""}) {
    if (const auto at = text.find(declaration); at != std::string::npos) {
      text.erase(at, std::string(declaration).size());
    }
  }
  std::string out;
  out.reserve(text.size() + 4096);
  std::map<std::string, int> seen;
  std::size_t i = 0;
  while (i < text.size()) {
    // An id attribute: ' id="' or " id='".
    const bool id = (text.compare(i, 5, " id=\"") == 0 || text.compare(i, 5, " id='") == 0);
    const bool href = text.compare(i, 7, "href=\"#") == 0 || text.compare(i, 7, "href='#") == 0;
    const bool url = text.compare(i, 5, "url(#") == 0;
    if (id) {
      const char quote = text[i + 4];
      const auto end = text.find(quote, i + 5);
      if (end == std::string::npos) break;
      const std::string name = text.substr(i + 5, end - i - 5);
      const int n = ++seen[name];
      out += text.substr(i, 5) + prefix + name + (n > 1 ? fmt::format("-{}", n) : "");
      i = end;
    } else if (href || url) {
      const std::size_t length = href ? 7 : 5;
      out += text.substr(i, length) + prefix;
      i += length;
    } else {
      out += text[i++];
    }
  }
  if (i < text.size()) out += text.substr(i);
  return out;
}

/// The text of the first <title> of an SVG, empty when there is none.
std::string svg_title(const std::string& svg) {
  const auto open = svg.find("<title>");
  const auto close = svg.find("</title>", open);
  if (open == std::string::npos || close == std::string::npos) return "";
  return html_unescaped(svg.substr(open + 7, close - open - 7));
}

/// Caption of a figure of scenario_figures (run_figures.hpp) from its file name's suffix.
std::string quantity_caption(const std::string& suffix) {
  static const std::map<std::string, std::string> kCaptions = {
      {"body_accel", "Body acceleration [m/s²]"},
      {"travel", "Suspension travel [m], positive in extension"},
      {"tyre_load", "Dynamic tyre load [N]"},
      {"road", "Road height [m]"},
      {"pressure", "Air-spring pressure, absolute [bar]"},
      {"command", "Valve command u [V]"},
      {"roll", "Roll angle [deg]"},
  };
  const auto found = kCaptions.find(suffix);
  if (found != kCaptions.end()) return found->second;
  std::string words = suffix;
  for (char& c : words) {
    if (c == '_') c = ' ';
  }
  return words;
}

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

constexpr const char* kFiguresNote =
    "<p class=\"note\">The figures are part of this page (their SVG files are in figures/ as "
    "well). Move the mouse over a figure for the values of the nearest samples; on a time axis "
    "the wheel zooms, dragging pans and a double click shows all again. The CSV files linked "
    "under each table lie in the folder of this page.</p>";

class Page {
 public:
  void add(const std::string& s) { fmt::format_to(std::back_inserter(out_), "{}\n", s); }
  std::string text() const { return fmt::to_string(out_); }

 private:
  fmt::memory_buffer out_;
};

/// One table cell with the end a run reached, highlighted when it is not "ok".
std::string status_cell(const SummaryEntry* e) {
  if (e == nullptr) return "<td>–</td>";
  const metrics::RunMetrics& m = e->metrics;
  const bool ok = m.status == "ok";
  const bool expected = m.status == e->expected_status;
  std::string text = fmt::format("{} at t = {:.4f} s", html_escaped(m.status), m.t_end_s);
  if (!expected) {
    text += " — UNEXPECTED, expected " + html_escaped(e->expected_status);
  } else if (!ok) {
    text += " (expected)";
  }
  const char* cls = !expected ? " class=\"status-unexpected\""
                    : !ok     ? " class=\"status-not-ok\""
                              : "";
  // The run's warnings beside how it ended, one a line.
  for (const std::string& w : m.warnings) {
    text += "<br><span class=\"warning\">warning: " + html_escaped(w) + "</span>";
  }
  return fmt::format("<td{}>{}</td>", cls, text);
}

void add_table(Page& page, const SummaryTable& table) {
  page.add("<table>");
  page.add(
      "<thead><tr><th>quantity</th><th>passive</th><th>active</th><th>improvement</th></tr>"
      "</thead>");
  page.add("<tbody>");
  for (const SummaryRow& r : table.rows) {
    const double percent = r.improvement_percent.value_or(0.0);
    const char* cls = percent > 0.0 ? "num better" : percent < 0.0 ? "num worse" : "num";
    page.add(fmt::format(
        "<tr><th scope=\"row\">{}</th><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"{}\">{}</td></tr>",
        with_superscripts(html_escaped(r.quantity)), with_superscripts(html_escaped(r.passive)),
        with_superscripts(html_escaped(r.active)), cls,
        html_escaped(r.improvement)));
  }
  page.add(fmt::format("<tr><th scope=\"row\">end</th>{}{}<td></td></tr>",
                       status_cell(table.passive), status_cell(table.active)));
  page.add("</tbody>");
  page.add("</table>");
}

void add_notes(Page& page, const SummaryTable& table) {
  if (table.notes.empty()) return;
  page.add("<ul class=\"notes\">");
  for (const std::string& n : table.notes) page.add("<li>" + html_escaped(n) + "</li>");
  page.add("</ul>");
}

/// The figures of a page, numbered in the order written; embedded from `folder` when set.
class Figures {
 public:
  explicit Figures(std::filesystem::path folder) : folder_(std::move(folder)) {}

  /// One <figure>; `caption` empty: the SVG's own title (or the file's stem).
  void add(Page& page, const std::string& file, const std::string& caption) {
    const std::string name = std::filesystem::path(file).filename().string();
    const std::string prefix = fmt::format("f{}-", ++count_);
    page.add("<figure>");
    std::string shown = caption;
    if (folder_.empty()) {
      if (shown.empty()) shown = std::filesystem::path(file).stem().string();
      const std::string url = html_escaped(url_path_encoded(file));
      page.add(fmt::format("<a href=\"{}\"><img src=\"{}\" alt=\"{}\"></a>", url, url,
                           html_escaped(shown)));
    } else {
      const std::filesystem::path path = folder_ / file;
      std::ifstream in(path, std::ios::binary);
      std::stringstream text;
      text << in.rdbuf();
      const std::string svg = embedded_svg(text.str(), prefix);
      if (!in.is_open() || svg.empty()) {
        throw std::runtime_error("cannot embed figure " + path.string() +
                                 ": missing or not an SVG");
      }
      if (shown.empty()) shown = svg_title(svg);
      if (shown.empty()) shown = std::filesystem::path(file).stem().string();
      page.add(fmt::format("<div class=\"plot\" role=\"img\" aria-label=\"{}\">",
                           html_escaped(shown)));
      page.add(svg);
      page.add("</div>");
    }
    page.add(fmt::format("<figcaption>{}<code>{}</code></figcaption>",
                         with_superscripts(html_escaped(shown)), html_escaped(name)));
    page.add("</figure>");
  }

 private:
  std::filesystem::path folder_;
  int count_ = 0;
};

/// Links to the CSV files of a test's runs that lie in `folder` (as write_outputs names
/// them, run_scenarios.hpp).
void add_csv_links(Page& page, const SummaryTable& table, const std::filesystem::path& folder) {
  if (folder.empty()) return;
  std::string links;
  for (const SummaryEntry* e : {table.passive, table.active}) {
    if (e == nullptr) continue;
    const std::string file = e->test + "_" + e->system + ".csv";
    if (!std::filesystem::exists(folder / file)) continue;
    links += fmt::format("<a href=\"{}\">{}</a>", html_escaped(url_path_encoded(file)),
                         html_escaped(file));
  }
  if (links.empty()) return;
  page.add("<p class=\"csv\">Traces (CSV, in the folder of this page): " + links + "</p>");
}

void add_lead_section(Page& page, Figures& figures, const ReportSection& section) {
  page.add(fmt::format("<section id=\"{}\">", html_escaped(id_of(section.id))));
  page.add("<h2>" + html_escaped(section.heading) + "</h2>");
  for (const std::string& p : section.paragraphs) {
    page.add("<p class=\"description\">" + html_escaped(p) + "</p>");
  }
  for (const ReportTable& table : section.tables) {
    page.add("<table>");
    if (!table.caption.empty()) page.add("<caption>" + html_escaped(table.caption) + "</caption>");
    page.add("<thead><tr>");
    for (const std::string& h : table.header) page.add("<th>" + html_escaped(h) + "</th>");
    page.add("</tr></thead><tbody>");
    for (const auto& row : table.rows) {
      std::string line = "<tr>";
      for (const std::string& cell : row) {
        line += "<td>" + with_superscripts(html_escaped(cell)) + "</td>";
      }
      page.add(line + "</tr>");
    }
    page.add("</tbody></table>");
  }
  if (!section.figures.empty()) {
    page.add("<div class=\"figures\">");
    for (const ReportFigure& f : section.figures) figures.add(page, f.file, f.caption);
    page.add("</div>");
  }
  page.add("</section>");
}

/// What wrote the page: provenance_sentence (summary.hpp), the command in <code>.
void add_provenance(Page& page, const Provenance& provenance) {
  std::string text = "Written by airsusp " + html_escaped(provenance.airsusp_version);
  if (!provenance.command_line.empty()) {
    text += ": <code>" + html_escaped(provenance.command_line) + "</code>";
  }
  page.add("<p class=\"note provenance\">" + text + ".</p>");
}

}  // namespace

std::string html_escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string index_html(const std::string& title, const std::vector<SummaryEntry>& entries,
                       const std::vector<std::string>& figure_files,
                       const ReportOptions& options) {
  const std::vector<SummaryTable> tables =
      options.run_tables ? summary_tables(entries) : std::vector<SummaryTable>{};
  std::vector<std::string> order;
  for (const SummaryTable& t : tables) order.push_back(t.test);
  // Each figure goes to the test whose name is the longest prefix of its file name + '_'.
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> figures_of;
  std::vector<std::string> other_figures;
  for (const std::string& file : figure_files) {
    const std::string stem = std::filesystem::path(file).stem().string();
    const std::string* owner = nullptr;
    for (const std::string& test : order) {
      const bool prefix = stem.size() > test.size() + 1 &&
                          stem.compare(0, test.size(), test) == 0 && stem[test.size()] == '_';
      if (prefix && (owner == nullptr || test.size() > owner->size())) owner = &test;
    }
    if (owner == nullptr) {
      other_figures.push_back(file);
    } else {
      figures_of[*owner].emplace_back(file, quantity_caption(stem.substr(owner->size() + 1)));
    }
  }

  Page page;
  page.add("<!DOCTYPE html>");
  page.add("<html lang=\"en\">");
  page.add("<head>");
  page.add("<meta charset=\"utf-8\">");
  page.add("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">");
  page.add("<title>" + html_escaped(title) + "</title>");
  page.add(std::string("<style>") + kStyle + "</style>");
  page.add("</head>");
  page.add("<body>");
  page.add("<h1>" + html_escaped(title) + "</h1>");
  if (options.provenance) add_provenance(page, *options.provenance);
  page.add("<p class=\"note\">" + with_superscripts(html_escaped(kSummaryIntroduction)) + "</p>");
  if (!figure_files.empty() && !options.folder.empty()) page.add(kFiguresNote);
  if (order.size() + options.lead_sections.size() > 1) {
    page.add("<nav><ul>");
    for (const ReportSection& section : options.lead_sections) {
      page.add(fmt::format("<li><a href=\"#{}\">{}</a></li>", html_escaped(id_of(section.id)),
                           html_escaped(section.heading)));
    }
    for (const std::string& test : order) {
      page.add(fmt::format("<li><a href=\"#{}\">{}</a></li>", html_escaped(id_of(test)),
                           html_escaped(test)));
    }
    page.add("</ul></nav>");
  }
  Figures figures(options.folder);
  for (const ReportSection& section : options.lead_sections) {
    add_lead_section(page, figures, section);
  }
  for (const SummaryTable& table : tables) {
    const std::string& test = table.test;
    page.add(fmt::format("<section id=\"{}\">", html_escaped(id_of(test))));
    page.add("<h2>" + html_escaped(test) + "</h2>");
    page.add("<p class=\"description\">" + html_escaped(table.description) + "</p>");
    add_table(page, table);
    add_csv_links(page, table, options.folder);
    add_notes(page, table);
    if (const auto found = figures_of.find(test); found != figures_of.end()) {
      page.add("<div class=\"figures\">");
      for (const auto& [file, caption] : found->second) figures.add(page, file, caption);
      page.add("</div>");
    }
    page.add("</section>");
  }
  if (!other_figures.empty()) {
    page.add("<section id=\"other-figures\">");
    page.add(order.empty() ? "<h2>Figures</h2>" : "<h2>Other figures</h2>");
    page.add("<div class=\"figures\">");
    for (const std::string& file : other_figures) figures.add(page, file, "");
    page.add("</div>");
    page.add("</section>");
  }
  page.add(
      fmt::format("<footer><p>Written by airsusp: {} runs, {} figures. "
                  "<span id=\"figures-loaded\"></span></p></footer>",
                  entries.size(), figure_files.size()));
  page.add(std::string("<script>") + kScript + "</script>");
  page.add("</body>");
  page.add("</html>");
  return page.text();
}

void write_index_html(const std::filesystem::path& folder, const std::string& title,
                      const std::vector<SummaryEntry>& entries,
                      const std::vector<std::string>& figure_files,
                      const ReportOptions& options) {
  std::filesystem::create_directories(folder);
  ReportOptions embedding = options;
  if (embedding.folder.empty()) embedding.folder = folder;
  write_file_atomically(folder / "index.html",
                        index_html(title, entries, figure_files, embedding));
}

}  // namespace airsusp::io
