// `airsusp compare` on the user's own scenarios, run as a user runs it: the passive car once
// per file, improvements over it, runs that end early without figures, named scatter points,
// and bad input refused before anything is written.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_runner.hpp"
#include "../support/scratch_dir.hpp"

namespace airsusp {
namespace {

namespace fs = std::filesystem;
using test::cli;
using test::slurp;

bool have_gnuplot() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

/// A fresh, empty folder for one test.
fs::path fresh_folder(const std::string& name) {
  const fs::path dir = airsusp::test::scratch_root() / ("airsusp_compare_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

/// The loaded car of the acceptance: realistic preset, 450 kg, ISO 8608 class C at 80 km/h.
constexpr const char* kHeavyCar =
    "name: heavy_c80\n"
    "preset: realistic\n"
    "duration_s: 3\n"
    "vehicle: {sprung_mass_kg: 450}\n"
    "road: {type: iso8608, road_class: C, speed_m_s: 22.2, seed: 1}\n";

/// Test 3a of the thesis (10 cm bump, thesis preset): the thesis backstepping's valve
/// inversion becomes singular at 0.581 s (actuator_limit), as in `airsusp reproduce`.
constexpr const char* kTest3a =
    "name: bump_10cm\n"
    "duration_s: 3\n"
    "road: {type: bump, start_s: 0.5, height_m: 0.10, frequency_Hz: 4}\n";

/// compare.csv as rows of cells by column name (no quoted cell holds a comma in these runs).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> names;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    if (names.empty()) {
      names = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) row[names[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

/// An improvement as the table writes it: "+8.6 %".
std::string fmt_percent(double value) { return fmt::format("{:+.1f} %", value); }

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(CompareCli, ImprovementsAreRecomputedFromSummaryJsonAndPassiveRunsOncePerFile) {
  const fs::path dir = fresh_folder("heavy");
  write(dir / "my.yaml", kHeavyCar);
  const bool figures = have_gnuplot();
  const auto o =
      cli(std::string("compare my.yaml -q --out out") + (figures ? "" : " --no-figures"), dir);
  ASSERT_EQ(o.status, 0) << o.output;
  const fs::path out = dir / "out";

  // summary.json: the passive car ran once, and each of the registry's controllers once.
  std::ifstream summary_file(out / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  std::map<std::string, int> runs_of_system;
  for (const auto& [key, run] : summary.items()) {
    if (key.rfind("heavy_c80__", 0) == 0) ++runs_of_system[key.substr(key.rfind('/') + 1)];
  }
  EXPECT_EQ(runs_of_system["passive"], 1);
  EXPECT_EQ(runs_of_system["active"], 4);  // backstepping, limited_backstepping, skyhook, lqr
  EXPECT_EQ(summary.size(), 5u + 1u);      // and the provenance

  // compare.csv: each improvement is 100 (passive − lqr) / passive of summary.json's figures.
  const auto rows = read_csv(out / "compare.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].at("controller"), "passive");
  EXPECT_EQ(rows[0].at("weighted_rms_body_accel_improvement_pct"), "");
  const auto& passive = summary.at("heavy_c80__passive/passive");
  const auto& lqr = summary.at("heavy_c80__lqr/active");
  const auto& lqr_row = rows[4];
  ASSERT_EQ(lqr_row.at("controller"), "lqr");
  const double a_w_passive = passive.at("weighted_rms_body_accel_m_s2").get<double>();
  const double a_w_lqr = lqr.at("weighted_rms_body_accel_m_s2").get<double>();
  EXPECT_NEAR(std::stod(lqr_row.at("weighted_rms_body_accel_improvement_pct")),
              100.0 * (a_w_passive - a_w_lqr) / a_w_passive, 1e-7);
  const double peak_passive = passive.at("max_abs_body_accel_m_s2").get<double>();
  const double peak_lqr = lqr.at("max_abs_body_accel_m_s2").get<double>();
  EXPECT_NEAR(std::stod(lqr_row.at("max_abs_body_accel_improvement_pct")),
              100.0 * (peak_passive - peak_lqr) / peak_passive, 1e-7);
  const auto travel = [](const nlohmann::json& run) {
    return std::max(run.at("max_travel_m").get<double>(), -run.at("min_travel_m").get<double>());
  };
  EXPECT_NEAR(std::stod(lqr_row.at("max_abs_travel_improvement_pct")),
              100.0 * (travel(passive) - travel(lqr)) / travel(passive), 1e-7);

  // compare.md and index.html: the comparison with its improvement columns; no per-run table.
  const std::string md = slurp(out / "compare.md");
  EXPECT_NE(md.find("| a_w better |"), std::string::npos) << md;
  const std::string a_w_cell = fmt_percent(100.0 * (a_w_passive - a_w_lqr) / a_w_passive);
  EXPECT_NE(md.find("| heavy_c80 | lqr | ok |"), std::string::npos) << md;
  EXPECT_NE(md.find(a_w_cell), std::string::npos) << a_w_cell << "\n" << md;
  const std::string html = slurp(out / "index.html");
  EXPECT_NE(html.find("<th>a_w better</th>"), std::string::npos);
  EXPECT_NE(html.find("<td>" + a_w_cell + "</td>"), std::string::npos);
  EXPECT_EQ(html.find("<h2>heavy_c80__lqr</h2>"), std::string::npos);
  EXPECT_LT(html.find("id=\"test-comparison\""), html.find("id=\"test-margins\""));

  if (figures) {
    // One figure per quantity with every run of the road overlaid, a legend entry each.
    for (const char* quantity : {"body_accel", "travel", "tyre_load"}) {
      const std::string svg =
          slurp(out / "figures" / (std::string("heavy_c80_") + quantity + ".svg"));
      for (const char* c : {"passive", "backstepping", "limited_backstepping", "skyhook", "lqr"}) {
        EXPECT_NE(svg.find(std::string(">") + c + "<"), std::string::npos) << quantity << " " << c;
      }
    }
    const std::string command = slurp(out / "figures" / "heavy_c80_command.svg");
    EXPECT_EQ(command.find(">passive<"), std::string::npos);  // the passive car has no valve
    EXPECT_NE(command.find(">lqr<"), std::string::npos);
    // The figures are part of the page, named in their captions.
    EXPECT_NE(html.find("<code>heavy_c80_travel.svg</code>"), std::string::npos);
    EXPECT_NE(html.find("<code>comfort_vs_travel.svg</code>"), std::string::npos);
    // Copied alone to another folder, the page still draws every figure compare wrote.
    if (fs::exists("/usr/bin/chromium")) {
      const fs::path alone = dir / "alone";
      fs::create_directories(alone);
      fs::copy_file(out / "index.html", alone / "index.html");
      std::size_t svgs = 0;
      for (const auto& e : fs::directory_iterator(out / "figures")) {
        svgs += e.path().extension() == ".svg";
      }
      const std::string dom =
          airsusp::test::shell(
              "cd '" + dir.string() +
              "' && timeout 90 /usr/bin/chromium --headless --no-sandbox --disable-gpu "
              "--disable-quic "
              "--no-first-run --disable-background-networking --disable-component-update "
              "--disable-sync --user-data-dir=profile --virtual-time-budget=5000 --dump-dom "
              "file://" +
              (alone / "index.html").string() + " 2>/dev/null")
              .output;
      const std::string drawn = fmt::format("data-figures-loaded=\"{}/{}\"", svgs, svgs);
      EXPECT_GE(svgs, 5u);
      EXPECT_NE(dom.find(drawn), std::string::npos) << drawn;
    }
  }
}

TEST(CompareCli, SameInputWritesTheSameBytes) {
  // The same command (its line is in the outputs) in two folders.
  const fs::path dir = fresh_folder("bytes");
  for (const char* run : {"a", "b"}) write(dir / run / "my.yaml", kHeavyCar);
  const auto a = cli("compare my.yaml --controllers lqr --no-figures --out out", dir / "a");
  const auto b = cli("compare my.yaml --controllers lqr --no-figures --out out", dir / "b");
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  for (const char* file : {"compare.md", "compare.csv", "summary.json", "index.html"}) {
    EXPECT_EQ(slurp(dir / "a" / "out" / file), slurp(dir / "b" / "out" / file)) << file;
  }
  // The table is printed too.
  EXPECT_NE(a.output.find("| heavy_c80 | lqr | ok |"), std::string::npos) << a.output;
}

TEST(CompareCli, ARunThatEndsEarlyHasNoFiguresAndExits1) {
  const fs::path dir = fresh_folder("early");
  write(dir / "t3a.yaml", kTest3a);
  const auto o = cli("compare t3a.yaml --controllers backstepping --no-figures -q --out out", dir);
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("airsusp: compare: bump_10cm/backstepping ended actuator_limit at "
                          "0.581 s of 3 s"),
            std::string::npos)
      << o.output;
  const auto rows = read_csv(dir / "out" / "compare.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("complete"), "true");
  EXPECT_NE(rows[0].at("weighted_rms_body_accel_m_s2"), "");
  EXPECT_EQ(rows[1].at("status"), "actuator_limit");
  EXPECT_EQ(rows[1].at("complete"), "false");
  EXPECT_NEAR(std::stod(rows[1].at("t_end_s")), 0.581, 0.001);
  EXPECT_EQ(rows[1].at("weighted_rms_body_accel_m_s2"), "");
  EXPECT_EQ(rows[1].at("weighted_rms_body_accel_improvement_pct"), "");
  const std::string md = slurp(dir / "out" / "compare.md");
  EXPECT_NE(md.find("| bump_10cm | backstepping | actuator_limit at 0.581 s of 3 s | — | — | — |"),
            std::string::npos)
      << md;
}

TEST(CompareCli, EveryScatterPointCarriesItsRoadsName) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = fresh_folder("scatter");
  write(dir / "c80.yaml", kHeavyCar);
  write(dir / "b50.yaml",
        "name: light_b50\npreset: realistic\nduration_s: 3\n"
        "road: {type: iso8608, road_class: B, speed_m_s: 13.9, seed: 2}\n");
  const auto o = cli("compare c80.yaml b50.yaml --controllers lqr,skyhook -q --out out", dir);
  ASSERT_EQ(o.status, 0) << o.output;
  const std::string svg = slurp(dir / "out" / "figures" / "comfort_vs_travel.svg");
  // A point per road and controller (passive, skyhook, lqr), each with its road's name
  // written whole (no enhanced-text subscripts of the underscores).
  EXPECT_EQ(count_of(svg, "<text>heavy_c80</text>"), 3u) << svg;
  EXPECT_EQ(count_of(svg, "<text>light_b50</text>"), 3u);
  for (const char* c : {"passive", "skyhook", "lqr"}) {
    EXPECT_NE(svg.find(std::string("<text>") + c + "</text>"), std::string::npos) << c;
  }
}

TEST(CompareCli, BadInputExits2AndWritesNothing) {
  const fs::path dir = fresh_folder("bad");
  write(dir / "my.yaml", kHeavyCar);
  write(dir / "twin.yaml", kHeavyCar);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"compare my.yaml --controllers lqr,fuzzy",
       "airsusp: error: --controllers: value 'fuzzy' is not a controller; accepted passive, "
       "backstepping, limited_backstepping, skyhook, lqr\n"},
      {"compare my.yaml --controllers lqr,lqr",
       "airsusp: error: --controllers: lqr is given twice; give each controller once\n"},
      // An empty name used to be dropped silently; a wrong case is pointed at its name.
      {"compare my.yaml --controllers lqr,,skyhook",
       "airsusp: error: --controllers: an empty name (item 2 of 3); give each controller once"},
      {"compare my.yaml --controllers passive",
       "airsusp: error: --controllers: value 'passive' alone compares nothing"},
      {"compare my.yaml --controllers LQR",
       "airsusp: error: --controllers: value 'LQR' is not a controller (did you mean 'lqr'?)"},
      {"compare missing.yaml", "airsusp: error: missing.yaml: cannot read the scenario file"},
      {"compare my.yaml --preset thesis", "airsusp: error: --preset: only for the built-in roads"},
      {"compare my.yaml --iso-duration 3",
       "airsusp: error: --iso-duration: only for the built-in roads"},
      {"compare my.yaml twin.yaml",
       "airsusp: error: twin.yaml: name: value 'heavy_c80' is already the name of my.yaml"},
      {"compare my.yaml --set vehicle.sprung_mass_kg=-1",
       "airsusp: error: --set vehicle.sprung_mass_kg=-1: vehicle.sprung_mass_kg: value -1 is "
       "out of range"},
      // The options of the built-in roads are blamed on the options, not on the internal
      // scenario text they are written into.
      {"compare --preset foo",
       "airsusp: error: --preset: value 'foo' is not one of thesis, realistic\n"},
      {"compare --iso-duration nan",
       "airsusp: error: --iso-duration: value 'nan' is not a finite number; accepted (0, 1e6] s\n"},
      // CLI11 read these as inf, 0 and "Could not convert".
      {"compare --iso-duration 1e400",
       "airsusp: error: --iso-duration: value '1e400' is not a finite number; accepted (0, 1e6] s\n"},
      {"compare --iso-duration ''",
       "airsusp: error: --iso-duration: value '' is not a finite number; accepted (0, 1e6] s\n"},
      {"compare --iso-duration abc",
       "airsusp: error: --iso-duration: value 'abc' is not a finite number; accepted (0, 1e6] s\n"},
      {"compare --iso-duration 0",
       "airsusp: error: --iso-duration: value 0 is out of range; accepted (0, 1e6] s\n"},
      {"compare --controllers ''",
       "airsusp: error: --controllers: an empty list; give at least one of"},
      {"compare --set vehicle.sprung_mass_kg=5000",
       "airsusp: error: compare:test2_bump_5cm with --controllers backstepping: --set "
       "vehicle.sprung_mass_kg=5000: vehicle.sprung_mass_kg: value 5000 kg with"},
  };
  for (const auto& [arguments, message] : cases) {
    SCOPED_TRACE(arguments);
    const auto o = cli(arguments + " --out out", dir);
    EXPECT_EQ(o.status, 2);
    EXPECT_EQ(o.output.rfind(message, 0), 0u) << o.output;
    EXPECT_EQ(count_of(o.output, "\n"), 1u) << o.output;  // one line
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

}  // namespace
}  // namespace airsusp
