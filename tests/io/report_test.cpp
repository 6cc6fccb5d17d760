// The report of a scenario end to end: test 2 simulated active and passive, its CSV files
// drawn by gnuplot (run_figures), the page that shows them (report_html), and a headless
// Chromium that loads the page from disk and counts the figures that decoded.

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/io/csv_writer.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/report_html.hpp"
#include "airsusp/io/run_figures.hpp"
#include "airsusp/io/summary.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "airsusp/sim/scenario.hpp"
#include "airsusp/sim/simulation.hpp"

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
      {"body_accel_m_s2", "[m/s^2]"}, {"travel_m", "[m]"},
      {"tyre_force_N", "[N]"},        {"road_m", "[m]"},
      {"pressure_Pa_abs", "[bar]"},   {"u_V", "[V]"},
      {"roll_deg", "[deg]"}};
  ASSERT_EQ(figures.size(), expected.size());
  for (std::size_t f = 0; f < figures.size(); ++f) {
    const io::Figure& fig = figures[f];
    EXPECT_EQ(fig.x_label, "time [s]") << fig.file_name;
    EXPECT_NE(fig.y_label.find(expected[f].second), std::string::npos) << fig.y_label;
    EXPECT_NE(fig.title.find("s - "), std::string::npos) << fig.title;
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
  EXPECT_EQ(io::html_escaped("<a href='x'>&\"</a>"),
            "&lt;a href=&#39;x&#39;&gt;&amp;&quot;&lt;/a&gt;");
}

// ---------------------------------------------------------------------------------------
// The real thing: test 2 simulated, drawn and shown.

class ReportOfTest2 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("airsusp_report_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    gnuplot_ = gnuplot_available();
    const sim::Scenario* test2 = nullptr;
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
    EXPECT_NE(text.find(fig.x_label), std::string::npos) << svg;  // time, or frequency (PSDs)
    // gnuplot's enhanced text sets "^2" as a superscript <tspan>: compare up to it.
    const std::string y_label = fig.y_label.substr(0, fig.y_label.find('^'));
    EXPECT_NE(text.find(y_label), std::string::npos) << svg << " lacks '" << y_label << "'";
    EXPECT_NE(y_label.find('['), std::string::npos) << "no unit in " << fig.y_label;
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
    EXPECT_NE(html_.find("<img src=\"" + file + "\""), std::string::npos) << file;
  }
  std::size_t images = 0;
  for (auto at = html_.find("<img "); at != std::string::npos; at = html_.find("<img ", at + 1)) {
    ++images;
  }
  EXPECT_EQ(images, figure_files_.size());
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
  // Self-contained: nothing fetched from elsewhere.
  EXPECT_EQ(html_.find("http://"), std::string::npos);
  EXPECT_EQ(html_.find("https://"), std::string::npos);
  EXPECT_EQ(html_.find("<link"), std::string::npos);
  EXPECT_EQ(html_.find("<script src"), std::string::npos);
}

TEST_F(ReportOfTest2, HeadlessChromiumLoadsEveryFigure) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed";
  const fs::path profile =
      fs::temp_directory_path() / ("airsusp_report_chromium_" + std::to_string(::getpid()));
  fs::remove_all(profile);
  fs::create_directories(profile);
  const std::string url = "file://" + fs::absolute(dir_ / "index.html").string();
  const std::string command =
      std::string("timeout 60 ") + kChromium +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --user-data-dir=" +
      shell_quoted(profile.string()) + " --virtual-time-budget=5000 --dump-dom " +
      shell_quoted(url) + " 2>/dev/null";
  std::string dom;
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr) << command;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) dom.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  std::error_code ec;
  fs::remove_all(profile, ec);
  ASSERT_EQ(status, 0) << "chromium failed or timed out: " << command;
  const std::string loaded =
      std::to_string(figures_.size()) + "/" + std::to_string(figures_.size());
  EXPECT_NE(dom.find("data-figures-loaded=\"" + loaded + "\""), std::string::npos)
      << "expected " << loaded << " figures loaded; the dumped DOM begins:\n"
      << dom.substr(0, 600);
  // The hostile description reached the browser as text, not as an element.
  EXPECT_NE(dom.find(kHostileEscaped), std::string::npos);
  EXPECT_EQ(dom.find(kHostile), std::string::npos);
}

}  // namespace
}  // namespace airsusp
