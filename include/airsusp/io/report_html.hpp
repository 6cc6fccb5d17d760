#pragma once
/// A report of a set of runs as one self-contained HTML page (`index.html`): per test the
/// summary table of summary.md (quantity, passive, active, improvement) and the test's
/// figures; no network, no external style sheet or script.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/io/summary.hpp"

namespace airsusp::io {

/// A table of a lead section: a header row and rows of cell texts (escaped when written).
struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// How a Markdown table shows its caption: a paragraph of its own or a bold one.
enum class CaptionStyle { kPlain, kBold };

/// A table as Markdown: its caption (if any) as a paragraph, the header, the rule and the
/// rows, one line each, with '|' in a cell escaped as "\|".
std::string markdown_table(const ReportTable& table, CaptionStyle caption = CaptionStyle::kPlain);

/// A figure of a lead section: its file (relative to the page's folder) and caption.
struct ReportFigure {
  std::string file;
  std::string caption;
};

/// A section written before the per-run tables, e.g. compare's comparison.
struct ReportSection {
  std::string id;  ///< anchor, letters, digits, '-', '_' (others become '-')
  std::string heading;
  std::vector<std::string> paragraphs;
  std::vector<ReportTable> tables;
  std::vector<ReportFigure> figures;
};

struct ReportOptions {
  std::vector<ReportSection> lead_sections;
  /// The summary.md table of every scenario (off for pages whose lead sections say it all).
  bool run_tables = true;
  /// The page's folder. When set, each figure's SVG is read from it and embedded in the
  /// page (ids prefixed "f<n>-" per figure, so that figures do not clash), and each run's
  /// CSV found there ("<test>_<system>.csv") is linked beside its table. Empty: figures as
  /// <img>, no CSV links. write_index_html sets it to its folder.
  std::filesystem::path folder{};
  /// What wrote the page (version, command line), shown under the title; none: not shown.
  std::optional<Provenance> provenance;
};

/// The page. Tests appear in the order of their first entry in `entries`; each figure of
/// `figure_files` (paths relative to the page's folder, e.g.
/// "figures/test2_bump_5cm_body_accel.svg") is shown under the test whose name is the
/// longest prefix of its file name followed by '_', the others under "Other figures".
/// Every string from the data is HTML-escaped and every path percent-encoded. A run whose
/// status is not "ok" is highlighted, more strongly when it differs from the expected one;
/// "^1.75" and the like in table cells are set as superscripts.
/// One inline script (no network) sets `data-figures-loaded="<shown>/<total>"` on <body>
/// once the page has loaded, counting the embedded SVGs with a non-empty bounding box and
/// the <img> elements that decoded (for a headless browser). On an embedded figure that
/// carries render_figures' axes (figures.hpp) it shows under the mouse the nearest sample
/// of every curve (and sets the SVG's `data-readout` to that text); on a numeric linear x
/// axis the wheel zooms the x axis about the mouse, dragging pans, a double click resets
/// (the SVG's `data-x-view` then holds the x range shown).
std::string index_html(const std::string& title, const std::vector<SummaryEntry>& entries,
                       const std::vector<std::string>& figure_files,
                       const ReportOptions& options = {});

/// Writes index_html(...) to `folder`/index.html atomically (see atomic_file.hpp),
/// creating `folder` if needed, with the figures embedded (options.folder = `folder` unless
/// set). Throws std::runtime_error naming the path on failure, a figure that cannot be read
/// included.
void write_index_html(const std::filesystem::path& folder, const std::string& title,
                      const std::vector<SummaryEntry>& entries,
                      const std::vector<std::string>& figure_files,
                      const ReportOptions& options = {});

/// `text` with & < > " ' replaced by their character references, safe in element content
/// and in quoted attribute values.
std::string html_escaped(const std::string& text);

}  // namespace airsusp::io
