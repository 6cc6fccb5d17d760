// The report of a scenario end to end: test 2 simulated active and passive, its CSV files
// drawn by gnuplot (run_figures), the page that shows them with its figures embedded
// (report_html), and a headless Chromium that loads the page copied alone into an empty
// folder, counts the figures it drew and reads values off a figure with the mouse; and
// reproduce's page, whose run that ended early is marked on its figures.

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "airsusp/experiments/reproduce.hpp"
#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/csv_writer.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/report_html.hpp"
#include "airsusp/io/run_figures.hpp"
#include "airsusp/io/summary.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "airsusp/io/scenario.hpp"
#include "airsusp/sim/simulation.hpp"
#include "../support/scratch_dir.hpp"

namespace airsusp {
namespace {

namespace fs = std::filesystem;
using sim::SuspensionSystem;

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr const char* kHostile = "<script>alert(1)</script>";
constexpr const char* kHostileEscaped = "&lt;script&gt;alert(1)&lt;/script&gt;";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

bool gnuplot_available() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

/// Name of trace column `column` (1-based) of a run of `system`.
std::string column_name(SuspensionSystem system, int column) {
  const auto names = sim::trace_columns(system);
  if (column < 1 || static_cast<std::size_t>(column) > names.size()) return "<out of range>";
  return names[static_cast<std::size_t>(column) - 1];
}

std::vector<std::string> file_names(const std::vector<io::Figure>& figures) {
  std::vector<std::string> names;
  names.reserve(figures.size());
  for (const auto& f : figures) names.push_back(f.file_name);
  return names;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The values of attribute `name` (quoted either way) wherever it follows a space.
std::vector<std::string> attribute_values(const std::string& html, const std::string& name) {
  std::vector<std::string> values;
  for (const char quote : {'"', '\''}) {
    const std::string start = " " + name + "=" + quote;
    for (auto at = html.find(start); at != std::string::npos; at = html.find(start, at + 1)) {
      const auto begin = at + start.size();
      values.push_back(html.substr(begin, html.find(quote, begin) - begin));
    }
  }
  return values;
}

/// `html` without its scripts.
std::string without_scripts(std::string html) {
  for (auto at = html.find("<script"); at != std::string::npos; at = html.find("<script", at)) {
    html.erase(at, html.find("</script>", at) + 9 - at);
  }
  return html;
}

/// Every id of the page is unique and every "#id" it refers to (href, xlink:href, url()) is
/// one of them; returns the number of references checked.
std::size_t expect_ids_unique_and_references_resolved(const std::string& page) {
  const std::string html = without_scripts(page);
  std::set<std::string> ids;
  for (const std::string& id : attribute_values(html, "id")) {
    EXPECT_TRUE(ids.insert(id).second) << "id " << id << " twice";
  }
  std::vector<std::string> references;
  for (const char* attribute : {"href", "xlink:href"}) {
    for (const std::string& v : attribute_values(html, attribute)) {
      if (!v.empty() && v[0] == '#') references.push_back(v.substr(1));
    }
  }
  for (auto at = html.find("url(#"); at != std::string::npos; at = html.find("url(#", at + 1)) {
    references.push_back(html.substr(at + 5, html.find(')', at) - at - 5));
  }
  for (const std::string& r : references) EXPECT_TRUE(ids.count(r)) << "#" << r << " is no id";
  return references.size();
}

/// Nothing the page loads or links lies elsewhere: no src at all, and every href is an
/// anchor of the page or a CSV file beside it.
void expect_self_contained(const std::string& page) {
  EXPECT_EQ(count_of(page, "<script"), 1u) << "one script for the page";
  const std::string html = without_scripts(page);  // its SVG namespace is no address
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  for (const char* reference : {"=\"figures/", "='figures/", "(figures/"}) {
    EXPECT_EQ(html.find(reference), std::string::npos) << reference;
  }
  for (const char* attribute : {"href", "xlink:href"}) {
    for (const std::string& v : attribute_values(html, attribute)) {
      const bool anchor = !v.empty() && v[0] == '#';
      const bool csv_beside = v.ends_with(".csv") && v.find('/') == std::string::npos;
      EXPECT_TRUE(anchor || csv_beside) << attribute << "=" << v;
    }
  }
}

/// The DOM headless Chromium has after loading `html` from disk (5 s of virtual time).
std::string chromium_dom(const fs::path& html) {
  const fs::path profile =
      airsusp::test::scratch_root() / ("airsusp_report_chromium_" + std::to_string(::getpid()));
  fs::remove_all(profile);
  fs::create_directories(profile);
  const std::string url = "file://" + fs::absolute(html).string();
  const std::string command =
      std::string("timeout 90 ") + kChromium +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --user-data-dir=" +
      shell_quoted(profile.string()) + " --virtual-time-budget=5000 --dump-dom " +
      shell_quoted(url) + " 2>/dev/null";
  std::string dom;
  FILE* pipe = ::popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr) << command;
  if (pipe == nullptr) return dom;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) dom.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  std::error_code ec;
  fs::remove_all(profile, ec);
  EXPECT_EQ(status, 0) << "chromium failed or timed out: " << command;
  return dom;
}

/// The value of attribute `name` of <body> in a dumped DOM, "" when absent.
std::string body_attribute(const std::string& dom, const std::string& name) {
  const auto body = dom.find("<body");
  const std::string start = " " + name + "=\"";
  const auto at = dom.find(start, body);
  if (body == std::string::npos || at == std::string::npos || at > dom.find('>', body)) return "";
  const auto begin = at + start.size();
  return dom.substr(begin, dom.find('"', begin) - begin);
}

/// `folder`/index.html copied alone into a fresh folder; returns the copy.
fs::path copied_alone(const fs::path& folder, const std::string& name) {
  const fs::path alone = airsusp::test::scratch_root() /
                         ("airsusp_report_alone_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(alone);
  fs::create_directories(alone);
  fs::copy_file(folder / "index.html", alone / "index.html");
  return alone / "index.html";
}

// ---------------------------------------------------------------------------------------
// scenario_figures on its own: which figures, which columns, which units.

TEST(ReportFigures, ColumnsComeFromTraceColumnsWithUnitsOnTheAxes) {
  const std::vector<io::RunCsv> runs = {{"passive", SuspensionSystem::kPassive, "/d/p.csv"},
                                        {"active", SuspensionSystem::kActive, "/d/a.csv"}};
  const auto figures = io::scenario_figures("s", runs, /*has_body_force=*/true);
  EXPECT_EQ(
      file_names(figures),
      (std::vector<std::string>{"s_body_accel.svg", "s_travel.svg", "s_tyre_load.svg", "s_road.svg",
                                "s_pressure.svg", "s_command.svg", "s_roll.svg"}));
  // Column of each figure's curves, and the unit of its y axis.
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"body_accel_m_s2", "[m/s²]"}, {"travel_m", "[m]"},
      {"tyre_force_N", "[N]"},        {"road_m", "[m]"},
      {"pressure_Pa_abs", "[bar]"},   {"u_V", "[V]"},
      {"roll_deg", "[deg]"}};
  ASSERT_EQ(figures.size(), expected.size());
  for (std::size_t f = 0; f < figures.size(); ++f) {
    const io::Figure& fig = figures[f];
    EXPECT_EQ(fig.x_label, "time [s]") << fig.file_name;
    EXPECT_NE(fig.y_label.find(expected[f].second), std::string::npos) << fig.y_label;
    EXPECT_NE(fig.title.find(" — s"), std::string::npos) << fig.title;
    EXPECT_TRUE(fig.x_markers.empty()) << fig.file_name << ": both runs ended ok";
    ASSERT_FALSE(fig.series.empty()) << fig.file_name;
    for (const io::Series& s : fig.series) {
      const SuspensionSystem system =
          s.csv == "/d/a.csv" ? SuspensionSystem::kActive : SuspensionSystem::kPassive;
      EXPECT_EQ(column_name(system, s.x_column), "t_s") << fig.file_name;
      EXPECT_EQ(column_name(system, s.y_column), expected[f].first) << fig.file_name;
      EXPECT_EQ(s.label, fig.file_name == "s_road.svg"         ? "road"
                         : system == SuspensionSystem::kActive ? "active"
                                                               : "passive");
    }
  }
  // Passive and active in one plot, road once, pressure and command of the active run only.
  EXPECT_EQ(figures[0].series.size(), 2u);
  EXPECT_EQ(figures[3].series.size(), 1u);
  ASSERT_EQ(figures[4].series.size(), 1u);
  EXPECT_EQ(figures[4].series[0].csv, "/d/a.csv");
  EXPECT_DOUBLE_EQ(figures[4].series[0].scale, 1e-5);  // Pa to bar
  EXPECT_EQ(figures[5].series.size(), 1u);
  EXPECT_EQ(figures[6].series.size(), 2u);
  // Titles in words.
  EXPECT_EQ(figures[0].title, "Body acceleration — s");
  EXPECT_EQ(figures[4].title, "Air-spring pressure (absolute) — s");
}

TEST(ReportFigures, RunThatEndedEarlyIsMarkedOnEveryFigureOfItsScenario) {
  const std::vector<io::RunCsv> runs = {
      {"passive", SuspensionSystem::kPassive, "p.csv", "ok", 3.0},
      {"active", SuspensionSystem::kActive, "a.csv", "actuator_limit", 0.5810081}};
  const auto figures = io::scenario_figures("t", runs, /*has_body_force=*/false);
  ASSERT_EQ(figures.size(), 6u);
  for (const io::Figure& fig : figures) {
    ASSERT_EQ(fig.x_markers.size(), 1u) << fig.file_name;
    EXPECT_DOUBLE_EQ(fig.x_markers[0].x, 0.5810081);
    EXPECT_EQ(fig.x_markers[0].label, "active ended at 0.581 s: actuator_limit");
  }
}

TEST(ReportFigures, UnitPowersBecomeSuperscriptCharacters) {
  EXPECT_EQ(io::with_unicode_powers("body acceleration [m/s^2]"), "body acceleration [m/s²]");
  EXPECT_EQ(io::with_unicode_powers("PSD [(m/s^2)^2/Hz]"), "PSD [(m/s²)²/Hz]");
  EXPECT_EQ(io::with_unicode_powers("A [m^2], V [m^3], k [1/m^4]"), "A [m²], V [m³], k [1/m⁴]");
  // Not a power of 2, 3 or 4: left as written.
  EXPECT_EQ(io::with_unicode_powers("y^21 and s^1.75 and x^"), "y^21 and s^1.75 and x^");
}

TEST(ReportFigures, PassiveOnlyHasNoPressureNorCommandAndNoForceNoRoll) {
  const auto figures = io::scenario_figures("p", {{"passive", SuspensionSystem::kPassive, "p.csv"}},
                                            /*has_body_force=*/false);
  EXPECT_EQ(file_names(figures), (std::vector<std::string>{"p_body_accel.svg", "p_travel.svg",
                                                           "p_tyre_load.svg", "p_road.svg"}));
  EXPECT_TRUE(io::scenario_figures("none", {}, true).empty());
}

// ---------------------------------------------------------------------------------------
// index_html on its own: escaping and the highlighting of runs that did not end "ok".

io::SummaryEntry entry(const std::string& system, const std::string& status,
                       const std::string& expected) {
  io::SummaryEntry e;
  e.test = "t<1>";
  e.description = "d";
  e.system = system;
  e.expected_status = expected;
  e.metrics.status = status;
  e.metrics.t_end_s = 1.0;
  return e;
}

TEST(MarkdownTable, EscapesBarsInCellsAndShowsTheCaptionPlainOrBold) {
  io::ReportTable t;
  t.caption = "Gain |H| per road";
  t.header = {"road", "a|b"};
  t.rows = {{"x|y", "1"}, {"z", ""}};
  EXPECT_EQ(io::markdown_table(t),
            "Gain |H| per road\n\n| road | a\\|b |\n|---|---|\n| x\\|y | 1 |\n| z |  |\n");
  EXPECT_EQ(io::markdown_table(t, io::CaptionStyle::kBold).substr(0, 23),
            "**Gain |H| per road**\n\n");
  t.caption.clear();
  EXPECT_EQ(io::markdown_table(t).substr(0, 13), "| road | a\\|b");
}

TEST(ReportHtml, HighlightsRunsThatDidNotEndOkAndEscapesNamesAndPaths) {
  const std::string page = io::index_html(
      "a & b", {entry("passive", "ok", "ok"), entry("active", "actuator_limit", "actuator_limit")},
      {"figures/t<1>_travel.svg", "figures/x\" onerror=\"y.svg"});
  EXPECT_NE(page.find("<title>a &amp; b</title>"), std::string::npos);
  EXPECT_NE(page.find("<h2>t&lt;1&gt;</h2>"), std::string::npos);
  EXPECT_EQ(page.find("t<1>"), std::string::npos);
  EXPECT_NE(page.find("src=\"figures/t%3C1%3E_travel.svg\""), std::string::npos);
  EXPECT_NE(page.find("src=\"figures/x%22%20onerror%3D%22y.svg\""), std::string::npos);
  EXPECT_EQ(page.find("onerror=\""), std::string::npos);
  EXPECT_NE(page.find("<td class=\"status-not-ok\">actuator_limit at t = 1.0000 s (expected)"),
            std::string::npos);
  EXPECT_EQ(page.find("status-unexpected\">"), std::string::npos);

  const std::string surprised = io::index_html("x", {entry("active", "solver_failure", "ok")}, {});
  EXPECT_NE(surprised.find("<td class=\"status-unexpected\">solver_failure at t = 1.0000 s — "
                           "UNEXPECTED, expected ok</td>"),
            std::string::npos);
  // Warnings beside the end, escaped.
  io::SummaryEntry warned = entry("active", "ok", "ok");
  warned.metrics.warnings = {"limit cycle of the command at 52 Hz from 0.90 s", "a <b>"};
  const std::string w = io::index_html("x", {warned}, {});
  EXPECT_NE(w.find("<td>ok at t = 1.0000 s<br><span class=\"warning\">warning: limit cycle of the "
                   "command at 52 Hz from 0.90 s</span><br><span class=\"warning\">warning: a "
                   "&lt;b&gt;</span></td>"),
            std::string::npos)
      << w;
  // A power in a cell is set as a superscript.
  io::SummaryEntry dosed = entry("active", "ok", "ok");
  dosed.metrics.vdv_m_s1_75 = 0.743;
  const std::string v = io::index_html("x", {dosed}, {});
  EXPECT_NE(v.find("0.743 m/s<sup>1.75</sup>"), std::string::npos);
  EXPECT_EQ(v.find("m/s^1.75"), std::string::npos);
  EXPECT_NE(v.find("dt)<sup>¼</sup>, the"), std::string::npos);
  EXPECT_EQ(io::html_escaped("<a href='x'>&\"</a>"),
            "&lt;a href=&#39;x&#39;&gt;&amp;&quot;&lt;/a&gt;");
}

TEST(ReportHtml, EmbeddedFiguresGetIdsOfTheirOwnAndKeepTheirReferences) {
  const fs::path dir =
      airsusp::test::scratch_root() / ("airsusp_report_embed_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "figures");
  // Two drawings with the same ids, one repeated within a drawing (as gnuplot's opaque key).
  const std::string svg =
      "<?xml version=\"1.0\"?>\n<svg viewBox=\"0 0 10 10\">\n<title>Two &amp; more</title>"
      "<defs><path id='dot' d='M0,0'/></defs><g id=\"plot_1\"><use xlink:href='#dot'/></g>"
      "<g id=\"plot_1\"></g><rect filter=\"url(#dot)\"/></svg>\n";
  for (const char* name : {"figures/a.svg", "figures/b.svg"}) {
    std::ofstream(dir / name, std::ios::binary) << svg;
  }
  io::write_index_html(dir, "t", {}, {"figures/a.svg", "figures/b.svg"});
  const std::string page = slurp(dir / "index.html");
  EXPECT_EQ(page.find("<?xml"), std::string::npos);
  for (const char* part :
       {"id='f1-dot'", "id=\"f1-plot_1\"", "id=\"f1-plot_1-2\"", "xlink:href='#f1-dot'",
        "url(#f1-dot)", "id='f2-dot'", "id=\"f2-plot_1-2\"", "url(#f2-dot)"}) {
    EXPECT_NE(page.find(part), std::string::npos) << part;
  }
  EXPECT_EQ(expect_ids_unique_and_references_resolved(page), 4u);
  // The caption of a figure of no test is the drawing's own title.
  EXPECT_NE(page.find("<figcaption>Two &amp; more<code>a.svg</code></figcaption>"),
            std::string::npos);
  expect_self_contained(page);
  // A figure that is not there: the page is not written.
  fs::remove(dir / "index.html");
  EXPECT_THROW(io::write_index_html(dir, "t", {}, {"figures/missing.svg"}), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "index.html"));
  std::error_code ec;
  fs::remove_all(dir, ec);
}

// ---------------------------------------------------------------------------------------
// The real thing: test 2 simulated, drawn and shown.

class ReportOfTest2 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = airsusp::test::scratch_root() / ("airsusp_report_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    gnuplot_ = gnuplot_available();
    const io::Scenario* test2 = nullptr;
    const auto tests = experiments::thesis_tests();
    for (const auto& t : tests) {
      if (t.name == "test2_bump_5cm") test2 = &t;
    }
    ASSERT_NE(test2, nullptr);
    std::vector<io::RunCsv> runs;
    for (const auto system : {SuspensionSystem::kPassive, SuspensionSystem::kActive}) {
      const sim::RunResult result = sim::simulate(experiments::setup_for(*test2, system));
      const fs::path csv = dir_ / (test2->name + "_" + sim::to_string(system) + ".csv");
      io::write_trace_csv(csv, result.trace, "test 2 for the report test");
      runs.push_back({sim::to_string(system), system, csv});
      io::SummaryEntry e;
      e.test = test2->name;
      e.description = test2->description + " " + kHostile;
      e.system = sim::to_string(system);
      e.expected_status = sim::to_string(test2->expected_status(system));
      e.metrics = metrics::compute_metrics(result);
      entries_.push_back(std::move(e));
    }
    figures_ = io::scenario_figures(test2->name, runs, !test2->setup.body_force.empty());
    for (const auto& f : figures_) figure_files_.push_back("figures/" + f.file_name);
    if (gnuplot_) io::render_figures(figures_, dir_ / "figures");
    io::write_index_html(dir_, "airsusp report: test 2", entries_, figure_files_);
    html_ = slurp(dir_ / "index.html");
  }

  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  void SetUp() override {
    if (!gnuplot_) GTEST_SKIP() << "gnuplot is not installed: no figures to show";
  }

  static inline fs::path dir_;
  static inline bool gnuplot_ = false;
  static inline std::vector<io::SummaryEntry> entries_;
  static inline std::vector<io::Figure> figures_;
  static inline std::vector<std::string> figure_files_;
  static inline std::string html_;
};

TEST_F(ReportOfTest2, SvgFiguresExistWellFormedWithUnitsOnTheAxes) {
  // Test 2 has no body force: no roll figure; both runs: pressure and command of the active.
  EXPECT_EQ(
      file_names(figures_),
      (std::vector<std::string>{"test2_bump_5cm_body_accel.svg", "test2_bump_5cm_travel.svg",
                                "test2_bump_5cm_tyre_load.svg", "test2_bump_5cm_road.svg",
                                "test2_bump_5cm_pressure.svg", "test2_bump_5cm_command.svg",
                                "test2_bump_5cm_psd_body_accel.svg", "test2_bump_5cm_psd_travel.svg",
                                "test2_bump_5cm_psd_tyre_load.svg"}));
  for (const io::Figure& fig : figures_) {
    const fs::path svg = dir_ / "figures" / fig.file_name;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    const std::string text = slurp(svg);
    EXPECT_EQ(text.rfind("<?xml", 0), 0u) << svg;
    EXPECT_NE(text.find("<svg"), std::string::npos) << svg;
    EXPECT_NE(text.find("</svg>"), std::string::npos) << svg;
    EXPECT_NE(text.find("<path"), std::string::npos) << svg << " has no curve";
    EXPECT_NE(text.find(io::with_unicode_powers(fig.x_label)), std::string::npos) << svg;
    const std::string y_label = io::with_unicode_powers(fig.y_label);
    EXPECT_NE(text.find(y_label), std::string::npos) << svg << " lacks '" << y_label << "'";
    EXPECT_NE(fig.y_label.find('['), std::string::npos) << "no unit in " << fig.y_label;
    // What a page's script needs: the axes as drawn, and the title in words; time axes zoom.
    EXPECT_NE(text.find(" data-plot-area=\""), std::string::npos) << svg;
    if (fig.x_label.rfind("time", 0) == 0) {
      EXPECT_NE(text.find("<svg data-x-range=\"0 "), std::string::npos) << svg;
      EXPECT_NE(text.find(" data-x-zoom=\"1\""), std::string::npos) << svg;
    }
    EXPECT_NE(text.find("<title>" + io::html_escaped(fig.title) + "</title>"), std::string::npos);
    EXPECT_EQ(text.find("x-marker"), std::string::npos) << svg << ": both runs ended ok";
  }
  // No temporaries left beside the figures.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "figures")) {
    EXPECT_EQ(e.path().extension(), ".svg") << e.path();
    ++files;
  }
  EXPECT_EQ(files, figures_.size());
}

TEST_F(ReportOfTest2, HtmlHoldsEveryFigureAndTheTableAndEscapesTheDescription) {
  for (const std::string& file : figure_files_) {
    const std::string name = fs::path(file).filename().string();
    EXPECT_NE(html_.find("<code>" + name + "</code></figcaption>"), std::string::npos) << file;
  }
  // Every figure embedded, none linked.
  EXPECT_EQ(count_of(html_, "<div class=\"plot\""), figure_files_.size());
  EXPECT_EQ(count_of(html_, "<svg "), figure_files_.size());
  EXPECT_EQ(count_of(html_, "<img"), 0u);
  EXPECT_GT(expect_ids_unique_and_references_resolved(html_), 6u * 5u);
  expect_self_contained(html_);
  // The runs' CSV files, linked beside the table.
  EXPECT_NE(html_.find("<p class=\"csv\">Traces (CSV, in the folder of this page): "
                       "<a href=\"test2_bump_5cm_passive.csv\">test2_bump_5cm_passive.csv</a>"
                       "<a href=\"test2_bump_5cm_active.csv\">test2_bump_5cm_active.csv</a></p>"),
            std::string::npos);
  // Captions in words with superscript units.
  EXPECT_NE(html_.find("<figcaption>Body acceleration [m/s²]<code>"), std::string::npos);
  EXPECT_EQ(html_.find("m/s^2"), std::string::npos);
  EXPECT_EQ(html_.find("m/s2"), std::string::npos);
  EXPECT_NE(html_.find("<h2>test2_bump_5cm</h2>"), std::string::npos);
  EXPECT_NE(html_.find("<th>quantity</th><th>passive</th><th>active</th><th>improvement</th>"),
            std::string::npos);
  for (const char* row :
       {"max |body acceleration|", "RMS body acceleration", "max suspension travel (extension)",
        "min suspension travel (compression)", "max |dynamic tyre load|", "command u range",
        "pressure range (absolute)"}) {
    EXPECT_NE(html_.find(std::string("<th scope=\"row\">") + row + "</th>"), std::string::npos)
        << row;
  }
  // Table 5.2's active peak body acceleration, as summary.json has it.
  EXPECT_NE(html_.find("1.396 m/s²"), std::string::npos);
  EXPECT_EQ(html_.find(kHostile), std::string::npos);
  EXPECT_NE(html_.find(kHostileEscaped), std::string::npos);
}

TEST_F(ReportOfTest2, HeadlessChromiumDrawsEveryFigureOfThePageCopiedAlone) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed";
  const fs::path alone = copied_alone(dir_, "test2");
  const std::string dom = chromium_dom(alone);
  std::error_code ec;
  fs::remove_all(alone.parent_path(), ec);
  const std::string drawn = std::to_string(figures_.size()) + "/" + std::to_string(figures_.size());
  EXPECT_EQ(body_attribute(dom, "data-figures-loaded"), drawn)
      << "the dumped DOM begins:\n"
      << dom.substr(0, 600);
  // The hostile description reached the browser as text, not as an element.
  EXPECT_NE(dom.find(kHostileEscaped), std::string::npos);
  EXPECT_EQ(dom.find(kHostile), std::string::npos);
}

/// Moves the mouse over the body acceleration figure at t = 1 s, then turns the wheel four
/// notches towards the reader there; puts the read-out and the x range shown on <body>.
constexpr const char* kMouseProbe = R"js(<script>
window.addEventListener('load', function () {
  var svg = document.querySelector('figure .plot > svg[data-x-zoom]');
  var box = svg.dataset.plotArea.split(' ').map(Number);
  var xr = svg.dataset.xRange.split(' ').map(Number);
  var p = svg.createSVGPoint();
  p.x = box[0] + (1.0 - xr[0]) / (xr[1] - xr[0]) * (box[2] - box[0]);
  p.y = (box[1] + box[3]) / 2;
  var c = p.matrixTransform(svg.getScreenCTM());
  svg.dispatchEvent(new MouseEvent('mousemove', {clientX: c.x, clientY: c.y, bubbles: true}));
  document.body.dataset.readout = svg.dataset.readout || 'none';
  for (var i = 0; i < 4; ++i) {
    svg.dispatchEvent(new WheelEvent('wheel', {clientX: c.x, clientY: c.y, deltaY: -100,
                                               bubbles: true, cancelable: true}));
  }
  document.body.dataset.xView = svg.dataset.xView || 'none';
  document.body.dataset.xRange = svg.dataset.xRange;
  document.body.dataset.yRange = svg.dataset.yRange;
});
</script>)js";

/// Column `name` of a trace CSV written by write_trace_csv, with its time column.
std::vector<std::pair<double, double>> csv_column(const fs::path& csv, SuspensionSystem system,
                                                  const std::string& name) {
  const auto names = sim::trace_columns(system);
  std::size_t column = 0;
  while (column < names.size() && names[column] != name) ++column;
  std::vector<std::pair<double, double>> rows;
  std::ifstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || !(std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-')) {
      continue;
    }
    std::vector<double> cells;
    std::stringstream cellstream(line);
    std::string cell;
    while (std::getline(cellstream, cell, ',')) cells.push_back(std::stod(cell));
    if (cells.size() > column) rows.emplace_back(cells[0], cells[column]);
  }
  return rows;
}

TEST_F(ReportOfTest2, MouseReadsTheNearestSamplesOffAFigureAndTheWheelZoomsItsTimeAxis) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed";
  const fs::path page = copied_alone(dir_, "probe");
  std::string html = slurp(page);
  html.insert(html.rfind("</body>"), kMouseProbe);
  std::ofstream(page, std::ios::binary) << html;
  const std::string dom = chromium_dom(page);
  std::error_code ec;
  fs::remove_all(page.parent_path(), ec);
  // "time 1 s; passive: -0.1234 m/s²; active: 0.05678 m/s²"
  const std::string readout = body_attribute(dom, "data-readout");
  ASSERT_EQ(readout.rfind("time ", 0), 0u) << readout;
  const double t = std::stod(readout.substr(5));
  EXPECT_NEAR(t, 1.0, 0.01) << readout;
  double y_min = 0.0, y_max = 0.0, x_min = 0.0, x_max = 0.0;
  std::stringstream(body_attribute(dom, "data-y-range")) >> y_min >> y_max;
  std::stringstream(body_attribute(dom, "data-x-range")) >> x_min >> x_max;
  ASSERT_GT(y_max, y_min);
  for (const auto system : {SuspensionSystem::kPassive, SuspensionSystem::kActive}) {
    const std::string label = std::string(sim::to_string(system)) + ": ";
    const auto at = readout.find(label);
    ASSERT_NE(at, std::string::npos) << readout;
    EXPECT_NE(readout.find(" m/s²", at), std::string::npos) << readout;
    const double shown = std::stod(readout.substr(at + label.size()));
    // The CSV's sample nearest to the time shown: the SVG holds it to 0.01 of a pixel of
    // ~400, the read-out to 4 digits.
    const auto rows =
        csv_column(dir_ / ("test2_bump_5cm_" + std::string(sim::to_string(system)) + ".csv"), system,
                   "body_accel_m_s2");
    ASSERT_FALSE(rows.empty());
    auto nearest = rows.front();
    for (const auto& r : rows) {
      if (std::abs(r.first - t) < std::abs(nearest.first - t)) nearest = r;
    }
    EXPECT_NEAR(shown, nearest.second, 1e-3 * (y_max - y_min) + 5e-4 * std::abs(nearest.second))
        << readout << " against the CSV at t = " << nearest.first << " s";
  }
  // Four notches of 0.8 each about t = 1 s: that time stays where it was on the axis.
  double from = 0.0, to = 0.0;
  std::stringstream(body_attribute(dom, "data-x-view")) >> from >> to;
  const double span = to - from;
  EXPECT_NEAR(span, std::pow(0.8, 4) * (x_max - x_min), 2e-3 * span);
  EXPECT_NEAR((1.0 - from) / span, (1.0 - x_min) / (x_max - x_min), 2e-3);
}

// ---------------------------------------------------------------------------------------
// reproduce's page: every figure embedded, the run that ended early marked.

class ReportOfReproduce : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    gnuplot_ = gnuplot_available();
    if (!gnuplot_) return;
    dir_ = airsusp::test::scratch_root() / ("airsusp_report_reproduce_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    experiments::reproduce({dir_, true});
    html_ = slurp(dir_ / "index.html");
    for (const auto& e : fs::directory_iterator(dir_ / "figures")) {
      if (e.path().extension() == ".svg") svgs_.push_back(e.path());
    }
  }

  static void TearDownTestSuite() {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }

  void SetUp() override {
    if (!gnuplot_) GTEST_SKIP() << "gnuplot is not installed: no figures to show";
  }

  static inline fs::path dir_;
  static inline bool gnuplot_ = false;
  static inline std::string html_;
  static inline std::vector<fs::path> svgs_;
};

TEST_F(ReportOfReproduce, PageCopiedAloneShowsEveryFigureWritten) {
  ASSERT_EQ(svgs_.size(), 11u + 7u + 5u * 6u + 6u * 3u);  // with each test's 3 PSDs
  EXPECT_EQ(count_of(html_, "<div class=\"plot\""), svgs_.size());
  expect_self_contained(html_);
  expect_ids_unique_and_references_resolved(html_);
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed";
  const fs::path alone = copied_alone(dir_, "reproduce");
  const std::string dom = chromium_dom(alone);
  std::error_code ec;
  fs::remove_all(alone.parent_path(), ec);
  const std::string drawn = std::to_string(svgs_.size()) + "/" + std::to_string(svgs_.size());
  EXPECT_EQ(body_attribute(dom, "data-figures-loaded"), drawn);
}

TEST_F(ReportOfReproduce, RunThatEndedEarlyIsMarkedOnEveryFigureOfItsTest) {
  // Test 3a's active run ends at the actuator's limit at 0.581 s; its passive run, and
  // every run of test 2, end ok.
  const std::string label = "active ended at 0.581 s: actuator_limit";
  std::size_t marked = 0;
  for (const fs::path& svg : svgs_) {
    const std::string name = svg.filename().string();
    const std::string text = slurp(svg);
    const bool spectrum = name.find("_psd_") != std::string::npos;
    if (spectrum && name.rfind("test3a_bump_10cm_psd", 0) == 0) {
      // A spectrum has no time axis: its legend says how long the run it is of ran.
      EXPECT_NE(text.find("active (to 0.581 s: actuator_limit)"), std::string::npos) << name;
    } else if (spectrum) {
      continue;
    } else if (name.rfind("test3a_bump_10cm_", 0) == 0 && name.find("area") == std::string::npos) {
      EXPECT_EQ(count_of(text, "<g class=\"x-marker\" data-x=\"0.581"), 1u) << name;
      EXPECT_EQ(count_of(text, ">" + label + "</text>"), 1u) << name;
      ++marked;
    } else if (name.rfind("test2_", 0) == 0) {
      EXPECT_EQ(text.find("x-marker"), std::string::npos) << name;
    }
  }
  EXPECT_EQ(marked, 6u);
  EXPECT_EQ(count_of(html_, ">" + label + "</text>"), 6u);
}

TEST_F(ReportOfReproduce, CaptionsAndTablesWriteUnitsWithSuperscripts) {
  EXPECT_EQ(count_of(html_, "<figcaption>Body acceleration [m/s²]<code>"), 6u);
  EXPECT_NE(html_.find("m/s<sup>1.75</sup>"), std::string::npos);
  EXPECT_EQ(html_.find("m/s^2"), std::string::npos);
  EXPECT_EQ(html_.find("m/s2"), std::string::npos);
  EXPECT_EQ(html_.find("m/s^1.75"), std::string::npos);
  // The thesis' figures, captioned by their titles in words.
  EXPECT_EQ(html_.find("<figcaption>fig5_"), std::string::npos);
}

}  // namespace
}  // namespace airsusp
