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
#include "report_assets.hpp"

namespace airsusp::io {

std::string markdown_table(const ReportTable& table, CaptionStyle caption) {
  fmt::memory_buffer out;
  const auto line = [&](const std::vector<std::string>& cells) {
    fmt::format_to(std::back_inserter(out), "|");
    for (const std::string& text : cells) {
      fmt::format_to(std::back_inserter(out), " ");
      for (const char c : text) {
        if (c == '|') out.push_back('\\');
        out.push_back(c);
      }
      fmt::format_to(std::back_inserter(out), " |");
    }
    fmt::format_to(std::back_inserter(out), "\n");
  };
  if (!table.caption.empty()) {
    if (caption == CaptionStyle::kBold) {
      fmt::format_to(std::back_inserter(out), "**{}**\n\n", table.caption);
    } else {
      fmt::format_to(std::back_inserter(out), "{}\n\n", table.caption);
    }
  }
  line(table.header);
  fmt::format_to(std::back_inserter(out), "|");
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    fmt::format_to(std::back_inserter(out), "---|");
  }
  fmt::format_to(std::back_inserter(out), "\n");
  for (const auto& row : table.rows) line(row);
  return fmt::to_string(out);
}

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
  page.add(std::string("<style>") + report_style() + "</style>");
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
  page.add(std::string("<script>") + report_script() + "</script>");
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
