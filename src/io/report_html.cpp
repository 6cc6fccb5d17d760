#include "airsusp/io/report_html.hpp"

#include <fmt/format.h>

#include <cstddef>
#include <iterator>
#include <map>
#include <optional>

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
figure img { display: block; width: 100%; height: auto; }
figcaption { margin-top: 6px; font-size: 14px; }
figcaption code { color: var(--muted); display: block; }
footer { margin-top: 40px; font-size: 13px; }
)";

constexpr const char* kScript = R"(
window.addEventListener('load', function () {
  var images = document.getElementsByTagName('img');
  var loaded = 0;
  for (var i = 0; i < images.length; ++i) {
    if (images[i].complete && images[i].naturalWidth > 0) ++loaded;
  }
  var count = loaded + '/' + images.length;
  document.body.dataset.figuresLoaded = count;
  var line = document.getElementById('figures-loaded');
  if (line) line.textContent = 'Figures loaded: ' + count + '.';
});
)";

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
        html_escaped(r.quantity), html_escaped(r.passive), html_escaped(r.active), cls,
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

void add_figure(Page& page, const std::string& file, const std::string& caption) {
  const std::string name = std::filesystem::path(file).filename().string();
  page.add("<figure>");
  const std::string url = html_escaped(url_path_encoded(file));
  page.add(fmt::format("<a href=\"{}\"><img src=\"{}\" alt=\"{}\"></a>", url, url,
                       html_escaped(caption)));
  page.add(fmt::format("<figcaption>{}<code>{}</code></figcaption>", html_escaped(caption),
                       html_escaped(name)));
  page.add("</figure>");
}

void add_lead_section(Page& page, const ReportSection& section) {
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
      for (const std::string& cell : row) line += "<td>" + html_escaped(cell) + "</td>";
      page.add(line + "</tr>");
    }
    page.add("</tbody></table>");
  }
  if (!section.figures.empty()) {
    page.add("<div class=\"figures\">");
    for (const ReportFigure& f : section.figures) add_figure(page, f.file, f.caption);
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
  page.add("<p class=\"note\">" + html_escaped(kSummaryIntroduction) + "</p>");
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
  for (const ReportSection& section : options.lead_sections) add_lead_section(page, section);
  for (const SummaryTable& table : tables) {
    const std::string& test = table.test;
    page.add(fmt::format("<section id=\"{}\">", html_escaped(id_of(test))));
    page.add("<h2>" + html_escaped(test) + "</h2>");
    page.add("<p class=\"description\">" + html_escaped(table.description) + "</p>");
    add_table(page, table);
    add_notes(page, table);
    if (const auto found = figures_of.find(test); found != figures_of.end()) {
      page.add("<div class=\"figures\">");
      for (const auto& [file, caption] : found->second) add_figure(page, file, caption);
      page.add("</div>");
    }
    page.add("</section>");
  }
  if (!other_figures.empty()) {
    page.add("<section id=\"other-figures\">");
    page.add(order.empty() ? "<h2>Figures</h2>" : "<h2>Other figures</h2>");
    page.add("<div class=\"figures\">");
    for (const std::string& file : other_figures) {
      add_figure(page, file, std::filesystem::path(file).stem().string());
    }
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
  write_file_atomically(folder / "index.html",
                        index_html(title, entries, figure_files, options));
}

}  // namespace airsusp::io
