// `reproduce` writes what it promises, the same bytes every time, and whole files only.

#include "airsusp/experiments/reproduce.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/provenance.hpp"
#include "../support/scratch_dir.hpp"

namespace airsusp {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = airsusp::test::scratch_root() / ("airsusp_test_" + name);
  fs::remove_all(dir);
  return dir;
}

bool gnuplot_available() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

TEST(Reproduce, TwoRunsWriteIdenticalBytes) {
  const bool figures = gnuplot_available();
  const fs::path a = fresh_dir("repro_a");
  const fs::path b = fresh_dir("repro_b");
  experiments::reproduce({a, figures});
  experiments::reproduce({b, figures});
  std::size_t compared = 0, csv = 0, svg = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(slurp(entry.path()), slurp(b / rel)) << rel << " differs between two runs";
    EXPECT_EQ(rel.string().find(".tmp-"), std::string::npos) << "temporary file left: " << rel;
    ++compared;
    csv += rel.extension() == ".csv";
    svg += rel.extension() == ".svg";
  }
  std::size_t in_b = 0;
  for (const auto& entry : fs::recursive_directory_iterator(b)) in_b += entry.is_regular_file();
  EXPECT_EQ(in_b, compared);
  // 12 CSV files and their 12 PSDs, summary.json, summary.md, index.html, the manifest
  // .airsusp-outputs and the figures: 11 of the thesis, and per test its own (7 with a body
  // force, 6 without; 4 for a passive-only run) and its 3 PSDs.
  EXPECT_EQ(csv, 24u);
  EXPECT_TRUE(fs::exists(a / "index.html"));
  EXPECT_EQ(svg, figures ? 11u + 7u + 5u * 6u + 6u * 3u : 0u);
  EXPECT_EQ(compared, csv + svg + 4u + 6u);  // and each scenario's <name>.resolved.yaml
}

TEST(Reproduce, SummaryJsonHoldsEveryRunWithItsStatusAndFigures) {
  const fs::path dir = fresh_dir("repro_json");
  const auto report = experiments::reproduce({dir, false});
  EXPECT_TRUE(report.all_as_expected);
  const auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
  for (const char* test :
       {"test1_roll", "test2_bump_5cm", "test3a_bump_10cm", "test3a_bump_10cm_area_0.021",
        "test3a_bump_10cm_area_0.021_v0_scaled", "test3b_rough_road"}) {
    for (const char* system : {"active", "passive"}) {
      const std::string key = std::string(test) + "/" + system;
      ASSERT_TRUE(j.contains(key)) << key;
      const auto& run = j.at(key);
      for (const char* field :
           {"status", "t_end_s", "max_abs_body_accel_m_s2", "rms_body_accel_m_s2", "max_travel_m",
            "min_travel_m", "max_abs_roll_deg", "u_min_V", "u_max_V", "p_min_bar", "p_max_bar",
            "mode_switches"}) {
        EXPECT_TRUE(run.contains(field)) << key << " lacks " << field;
      }
      EXPECT_EQ(run.at("status") != "ok", run.contains("reason")) << key;
    }
  }
  EXPECT_EQ(j.at("test3a_bump_10cm/active").at("status"), "actuator_limit");
  EXPECT_TRUE(j.at("test2_bump_5cm/passive").at("u_min_V").is_null());
  EXPECT_NEAR(j.at("test2_bump_5cm/active").at("max_abs_body_accel_m_s2").get<double>(), 1.3964,
              1e-4);
  // The CSV header carries units, pressure absolute.
  std::ifstream csv(dir / "test2_bump_5cm_active.csv");
  // After the comment lines: the version, the scenario's set-up and how the run ended.
  std::string comment, header;
  std::getline(csv, comment);
  EXPECT_EQ(comment, std::string("# airsusp ") + io::library_version());
  while (std::getline(csv, header) && header.rfind("# ", 0) == 0) comment = header;
  EXPECT_EQ(comment.rfind("# airsusp active run of test2_bump_5cm: status ok", 0), 0u) << comment;
  EXPECT_NE(header.find("t_s,road_m,body_m"), std::string::npos);
  EXPECT_NE(header.find("pressure_Pa_abs"), std::string::npos);
  // summary.md has Table 5.2's layout for every test.
  const std::string md = slurp(dir / "summary.md");
  EXPECT_NE(md.find("| quantity | passive | active | improvement |"), std::string::npos);
  EXPECT_NE(md.find("## test3b_rough_road"), std::string::npos);
}

TEST(AtomicFile, AFailedWriteLeavesTheTargetUntouchedAndNoTemporary) {
  const fs::path dir = fresh_dir("atomic");
  fs::create_directories(dir);
  const fs::path target = dir / "out.txt";
  io::write_file_atomically(target, "first");
  EXPECT_EQ(slurp(target), "first");
  io::write_file_atomically(target, "second");
  EXPECT_EQ(slurp(target), "second");
  // A target whose folder does not exist: an error naming the path, nothing written.
  const fs::path missing = dir / "no_such_folder" / "out.txt";
  try {
    io::write_file_atomically(missing, "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace airsusp
