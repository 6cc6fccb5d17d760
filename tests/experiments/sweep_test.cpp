// The sweep: its argument syntax and messages, the run numbering, the counter-based samples,
// and the property it exists for: the same table whatever the thread count and however the
// runs are split into shards, with memory bounded by the reorder window.

#include "airsusp/experiments/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "airsusp/experiments/thesis_tests.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "../support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace airsusp::experiments;

std::string thesis_text(const std::string& file_name) {
  for (const auto& t : thesis_scenario_texts()) {
    if (file_name == t.file_name) return t.text;
  }
  return "";
}

/// Test 2, active only, 1 s simulated: the bump and its settling.
SweepSpec small_spec() {
  SweepSpec spec;
  spec.scenario_yaml = thesis_text("test2_bump_5cm.yaml");
  spec.origin = "test2";
  spec.overrides = {"systems=active", "duration_s=1.0"};
  // 4 × 3 = 12 runs.
  spec.vary = {"air_spring.stiffness_N_m=15000:30000:4", "vehicle.damping_N_s_m=800,1000,1200"};
  return spec;
}

/// The message of the SweepError (or ScenarioError) `f` throws; "" when it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const airsusp::io::ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string text_of(const SweepValue& v) {
  if (std::holds_alternative<double>(v)) return std::to_string(std::get<double>(v));
  if (std::holds_alternative<std::string>(v)) return std::get<std::string>(v);
  return "";
}

std::size_t column_index(const SweepTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

/// "<prefix><i>.csv" (built by a stream: GCC 12 warns falsely of "literal" + std::string).
std::string csv_name(const std::string& prefix, std::size_t i) {
  std::ostringstream s;
  s << prefix << i << ".csv";
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = airsusp::test::scratch_root() / ("airsusp_sweep_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_table(const fs::path& path, const SweepTable& t) {
  SweepCsvWriter w(path, t.fingerprint, t.run_count, t.range, t.columns);
  for (const auto& row : t.rows) w.write(row);
  w.commit();
}

// ---------------------------------------------------------------------------------------
// Syntax.

TEST(SweepVary, ListsAndRanges) {
  const SweepAxis list = parse_vary("controller.type=lqr, skyhook");
  EXPECT_EQ(list.key, "controller.type");
  ASSERT_EQ(list.values.size(), 2u);
  EXPECT_EQ(std::get<std::string>(list.values[1]), "skyhook");

  const SweepAxis numbers = parse_vary("vehicle.sprung_mass_kg=280,1e3");
  EXPECT_EQ(std::get<double>(numbers.values[1]), 1000.0);

  // START + (STOP − START) i / (N − 1), the ends exact.
  const SweepAxis linear = parse_vary("k=0:1:11");
  ASSERT_EQ(linear.values.size(), 11u);
  EXPECT_EQ(std::get<double>(linear.values[0]), 0.0);
  EXPECT_EQ(std::get<double>(linear.values[3]), 0.3);
  EXPECT_EQ(std::get<double>(linear.values[10]), 1.0);

  const SweepAxis geometric = parse_vary("valve.max_area_m2=1e-5:1e-3:3:log");
  ASSERT_EQ(geometric.values.size(), 3u);
  EXPECT_EQ(std::get<double>(geometric.values[0]), 1e-5);
  EXPECT_NEAR(std::get<double>(geometric.values[1]), 1e-4, 1e-18);
  EXPECT_EQ(std::get<double>(geometric.values[2]), 1e-3);
}

TEST(SweepVary, MalformedArgumentsNameTheArgumentAndTheAcceptedForms) {
  for (const std::string bad : {"k=1:2", "k", "=1,2", "k=", "k=1,,2", "k=a:2:3", "k=0:1:0",
                                "k=0:1:2.5", "k=0:1:5:log", "k=1:2:3:lin", "k=1:2:1"}) {
    const std::string message = error_of([&] { parse_vary(bad); });
    EXPECT_EQ(message.rfind("--vary " + bad + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("key.path=START:STOP:N"), std::string::npos) << message;
  }
  EXPECT_NE(error_of([] { parse_vary("k=1:2"); }).find("not 2 parts"), std::string::npos);
}

TEST(SweepDistributionSyntax, MalformedArgumentsNameTheArgumentAndTheAcceptedForms) {
  for (const std::string bad : {"k=normal(1)", "k=gauss(1,2)", "k=normal(1,-2)", "k=uniform(2,1)",
                                "k=normal 1,2", "k=normal(a,1)", "normal(1,2)"}) {
    const std::string message = error_of([&] { parse_distribution(bad); });
    EXPECT_EQ(message.rfind("--distribution " + bad + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("key.path=normal(mu,sigma) or key.path=uniform(a,b)"), std::string::npos)
        << message;
  }
  const SweepDistribution d = parse_distribution("vehicle.sprung_mass_kg = normal(290, 15)");
  EXPECT_EQ(d.key, "vehicle.sprung_mass_kg");
  EXPECT_EQ(d.kind, DistributionKind::kNormal);
  EXPECT_EQ(d.a, 290.0);
  EXPECT_EQ(d.b, 15.0);
}

// ---------------------------------------------------------------------------------------
// Samples.

TEST(SweepSampling, ValuesArePinnedByTheirDefinition) {
  // Computed independently (Python integers): SplitMix64 over seed, FNV-1a of the key and
  // the sample index, then ((bits >> 11) + 0.5) / 2^53.
  EXPECT_EQ(sample_uniform(1, "vehicle.sprung_mass_kg", 0), 0.6066027036183101);
  EXPECT_EQ(sample_uniform(1, "vehicle.sprung_mass_kg", 1), 0.09123017216476587);
  EXPECT_EQ(sample_uniform(7, "air_spring.stiffness_N_m", 123456789), 0.5147516303932587);
  // A draw depends on the seed, the key and the sample, and on nothing else.
  EXPECT_NE(sample_uniform(2, "vehicle.sprung_mass_kg", 0), 0.6066027036183101);
  EXPECT_NE(sample_uniform(1, "vehicle.unsprung_mass_kg", 0), 0.6066027036183101);
  const SweepDistribution d = parse_distribution("vehicle.sprung_mass_kg=normal(290,15)");
  EXPECT_NEAR(sample_value(d, 1, 0), 290.0 + 15.0 * 0.27047533118749906967, 1e-12);
}

TEST(SweepSampling, NormalQuantileAgreesWithAHighPrecisionReference) {
  // Φ⁻¹ by root finding at 60 digits (mpmath), rounded: the centre and both tail branches.
  const std::pair<double, double> cases[] = {
      {0.5, 0.0},
      {0.975, 1.9599639845400538556},
      {0.3, -0.52440051270804081597},
      {0.02, -2.0537489106318230443},
      {0.999, 3.0902323061678132778},
      {1e-10, -6.3613409024040561991},
      {1e-20, -9.2623400897984075737},
      {1e-300, -37.047096299361199237},
  };
  for (const auto& [p, x] : cases) {
    EXPECT_NEAR(normal_quantile(p), x, 4e-16 * std::max(1.0, std::fabs(x))) << "p = " << p;
  }
  // Symmetric: Φ⁻¹(1 − p) = −Φ⁻¹(p) where 1 − p is exact.
  EXPECT_EQ(normal_quantile(0.25), -normal_quantile(0.75));
  EXPECT_THROW(normal_quantile(0.0), std::invalid_argument);
  EXPECT_THROW(normal_quantile(1.0), std::invalid_argument);
}

TEST(SweepSampling, DrawsHaveTheMomentsOfTheirDistribution) {
  const SweepDistribution normal = parse_distribution("k=normal(290,15)");
  const SweepDistribution uniform = parse_distribution("k=uniform(-2,6)");
  constexpr int kN = 40000;
  double sum = 0, sum2 = 0, below = 0, usum = 0, umin = 1e9, umax = -1e9;
  for (int s = 0; s < kN; ++s) {
    const double x = sample_value(normal, 3, static_cast<std::uint64_t>(s));
    sum += x;
    sum2 += x * x;
    if (x < 290.0 - 1.959963984540054 * 15.0) ++below;
    const double u = sample_value(uniform, 3, static_cast<std::uint64_t>(s));
    usum += u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
  }
  const double mean = sum / kN;
  const double sd = std::sqrt(sum2 / kN - mean * mean);
  // Four standard errors.
  EXPECT_NEAR(mean, 290.0, 4 * 15.0 / std::sqrt(kN));
  EXPECT_NEAR(sd, 15.0, 4 * 15.0 / std::sqrt(2.0 * kN));
  EXPECT_NEAR(below / kN, 0.025, 4 * std::sqrt(0.025 * 0.975 / kN));
  EXPECT_NEAR(usum / kN, 2.0, 4 * 8.0 / std::sqrt(12.0 * kN));
  EXPECT_GE(umin, -2.0);
  EXPECT_LT(umax, 6.0);
}

// ---------------------------------------------------------------------------------------
// The plan.

TEST(SweepPlanTest, RunsAreRowMajorWithTheSamplesOfAPointTogether) {
  SweepSpec spec = small_spec();
  spec.vary = {"vehicle.damping_N_s_m=800,1000,1200", "air_spring.stiffness_N_m=15000,25000"};
  spec.distributions = {"vehicle.sprung_mass_kg=normal(290,5)"};
  spec.samples = 2;
  const SweepPlan plan = make_sweep_plan(spec);
  EXPECT_EQ(plan.grid_points, 6u);
  ASSERT_EQ(plan.run_count, 12u);
  auto inputs = [&](std::uint64_t r) {
    const auto o = run_overrides(plan, r);
    return o[0].value + "/" + o[1].value + "/" + o[2].value;
  };
  const std::string m0 = run_overrides(plan, 0)[2].value;
  const std::string m1 = run_overrides(plan, 1)[2].value;
  EXPECT_NE(m0, m1);
  EXPECT_EQ(inputs(0), "800/15000/" + m0);
  EXPECT_EQ(inputs(1), "800/15000/" + m1);
  EXPECT_EQ(inputs(2), "800/25000/" + m0);  // every grid point sees the same samples
  EXPECT_EQ(inputs(4), "1000/15000/" + m0);
  EXPECT_EQ(inputs(11), "1200/25000/" + m1);
  EXPECT_EQ(run_overrides(plan, 3)[2].path, "vehicle.sprung_mass_kg");
}

TEST(SweepPlanTest, AnUnknownKeyGetsTheSameDidYouMeanAsSet) {
  SweepSpec spec = small_spec();
  spec.vary = {"vehicle.sprung_mass=280,300"};
  const std::string message = error_of([&] { make_sweep_plan(spec); });
  std::string set_message = error_of([&] {
    airsusp::io::load_scenario_text(spec.scenario_yaml, "test2", ".",
                                    {{"vehicle.sprung_mass", "280"}});
  });
  // The loader's words after its location, with --vary named instead of --set.
  const std::string tail = set_message.substr(set_message.find(": "));
  EXPECT_EQ(message, "--vary vehicle.sprung_mass=280,300 (value 280)" + tail);
  EXPECT_NE(message.find("unknown key; did you mean 'sprung_mass_kg'?"), std::string::npos);
}

TEST(SweepPlanTest, EveryValueOfAnAxisIsCheckedNotOnlyItsEnds) {
  SweepSpec spec = small_spec();
  spec.vary = {"vehicle.sprung_mass_kg=300,-1,250"};
  EXPECT_EQ(error_of([&] { make_sweep_plan(spec); }),
            "--vary vehicle.sprung_mass_kg=300,-1,250 (value -1): vehicle.sprung_mass_kg: value -1 "
            "is out of range; accepted (0, inf) kg");
}

TEST(SweepPlanTest, TheExtremesADistributionDrawsAreChecked) {
  SweepSpec spec = small_spec();
  spec.vary.clear();
  spec.distributions = {"vehicle.sprung_mass_kg=normal(290,200)"};
  spec.samples = 50;
  const std::string message = error_of([&] { make_sweep_plan(spec); });
  EXPECT_EQ(message.rfind("--distribution vehicle.sprung_mass_kg=normal(290,200) (sample ", 0), 0u)
      << message;
  EXPECT_NE(message.find("is out of range; accepted (0, inf) kg"), std::string::npos) << message;
  spec.distributions = {"vehicle.sprung_mass_kg=normal(290,15)"};
  EXPECT_EQ(make_sweep_plan(spec).run_count, 50u);
}

TEST(SweepPlanTest, ACombinationNoSingleValueShowsIsFoundBeforeAnythingRuns) {
  SweepSpec spec = small_spec();
  // Each value is valid with the other axis at its first value: 500 kg on 0.0075 m^2 needs
  // 7.5 bar, 290 kg on 0.005 m^2 6.7 bar; 500 kg on 0.005 m^2 needs 10.8 bar, past 8 bar.
  spec.vary = {"vehicle.sprung_mass_kg=290,500", "air_spring.effective_area_m2=0.0075,0.005"};
  const SweepPlan plan = make_sweep_plan(spec);
  const std::string message = error_of([&] { validate_sweep_runs(plan, {0, plan.run_count}, 2); });
  EXPECT_EQ(
      message.rfind("run 3 (vehicle.sprung_mass_kg=500, air_spring.effective_area_m2=0.005): ", 0),
      0u)
      << message;
  EXPECT_NE(message.find("gives the static pressure that carries the body P0 = Patm + Mb g / "
                         "A(0) = 10.81 bar, above the spring's working range [1, 8] bar"),
            std::string::npos)
      << message;
  EXPECT_EQ(error_of([&] { validate_sweep_runs(plan, {0, 3}, 2); }), "");
}

TEST(SweepPlanTest, RefusesAKeyGivenTwiceAndSamplesWithoutADistribution) {
  SweepSpec spec = small_spec();
  spec.distributions = {"vehicle.damping_N_s_m=uniform(800,1200)"};
  EXPECT_NE(error_of([&] {
              make_sweep_plan(spec);
            }).find("key vehicle.damping_N_s_m is already varied by --vary"),
            std::string::npos);
  spec = small_spec();
  spec.samples = 5;
  EXPECT_EQ(
      error_of([&] { make_sweep_plan(spec); }).rfind("--samples 5: needs a --distribution", 0), 0u);
}

TEST(SweepPlanTest, TheFingerprintIsThePlans) {
  const std::string fp = make_sweep_plan(small_spec()).fingerprint;
  EXPECT_EQ(fp.size(), 16u);
  EXPECT_EQ(make_sweep_plan(small_spec()).fingerprint, fp);
  // The same text from a file: the same sweep, wherever the file is.
  const fs::path dir = fresh_dir("fingerprint");
  std::ofstream(dir / "t2.yaml") << thesis_text("test2_bump_5cm.yaml");
  SweepSpec from_file = small_spec();
  from_file.scenario_yaml.clear();
  from_file.scenario_file = dir / "t2.yaml";
  EXPECT_EQ(make_sweep_plan(from_file).fingerprint, fp);
  SweepSpec other = small_spec();
  other.vary[1] = "vehicle.damping_N_s_m=800,1000,1300";
  EXPECT_NE(make_sweep_plan(other).fingerprint, fp);
  other = small_spec();
  other.overrides.push_back("road.height_m=0.04");
  EXPECT_NE(make_sweep_plan(other).fingerprint, fp);
  other = small_spec();
  other.distributions = {"vehicle.sprung_mass_kg=normal(290,5)"};
  const std::string with_samples = make_sweep_plan(other).fingerprint;
  other.seed = 2;
  EXPECT_NE(make_sweep_plan(other).fingerprint, with_samples);
}

TEST(SweepShards, SlicesAreDisjointContiguousAndCoverEveryRun) {
  EXPECT_EQ(shard_range(10, 0, 4), (RunRange{0, 3}));
  EXPECT_EQ(shard_range(10, 1, 4), (RunRange{3, 6}));
  EXPECT_EQ(shard_range(10, 2, 4), (RunRange{6, 8}));
  EXPECT_EQ(shard_range(10, 3, 4), (RunRange{8, 10}));
  EXPECT_EQ(shard_range(2, 3, 4).size(), 0u);  // more shards than runs: some are empty
  for (std::uint64_t n : {1u, 7u, 1000u, 1001u}) {
    std::uint64_t next = 0;
    for (std::uint64_t i = 0; i < 7; ++i) {
      const RunRange r = shard_range(n, i, 7);
      EXPECT_EQ(r.begin, next);
      next = r.end;
    }
    EXPECT_EQ(next, n);
  }
  EXPECT_EQ(parse_shard("2/4"), (std::pair<std::uint64_t, std::uint64_t>{2, 4}));
  for (const std::string bad : {"4/4", "a/4", "1", "-1/4", "1/0", "1/4/2"}) {
    EXPECT_EQ(error_of([&] { parse_shard(bad); }).rfind("--shard " + bad + ": expected I/N", 0), 0u)
        << bad;
  }
}

// ---------------------------------------------------------------------------------------
// Running.

TEST(SweepRun, TheTableIsTheSameOnOneAndOnTwoThreads) {
  const SweepPlan plan = make_sweep_plan(small_spec());
  SweepOptions one;
  one.threads = 1;
  SweepOptions two;
  two.threads = 2;
  two.window_per_thread = 1;
  const SweepTable a = run_sweep_table(plan, {0, plan.run_count}, one);
  const SweepTable b = run_sweep_table(plan, {0, plan.run_count}, two);
  ASSERT_EQ(a.rows.size(), 12u);
  EXPECT_EQ(sweep_table_csv(a), sweep_table_csv(b));
  // A real sweep: every run ended ok, and a stiffer spring costs the controller more air
  // (the backstepping law cancels Ka and Ca, so the body barely notices them).
  const std::size_t status = column_index(a, "status");
  const std::size_t air = column_index(a, "air_mass_used_kg");
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    EXPECT_EQ(a.rows[r].run, r);
    EXPECT_EQ(std::get<std::string>(a.rows[r].values[status]), "ok");
  }
  EXPECT_GT(std::get<double>(a.rows[9].values[air]), 1.1 * std::get<double>(a.rows[0].values[air]));
}

TEST(SweepRun, ARowHoldsWhatARunOfTheSameScenarioGives) {
  const SweepPlan plan = make_sweep_plan(small_spec());
  const std::uint64_t run = 7;  // Ka = 25000 (third of 4), Ca = 1000 (second of 3)
  const std::vector<SweepRow> rows = run_rows(plan, run);
  ASSERT_EQ(rows.size(), 1u);
  const auto scenario =
      airsusp::io::load_scenario_text(thesis_text("test2_bump_5cm.yaml"), "test2", ".",
                                      {{"systems", "active"},
                                       {"duration_s", "1.0"},
                                       {"air_spring.stiffness_N_m", "25000"},
                                       {"vehicle.damping_N_s_m", "1000"}});
  const auto setup = scenario.setup_for(airsusp::sim::SuspensionSystem::kActive);
  const auto m = airsusp::metrics::compute_metrics(airsusp::sim::simulate(setup),
                                                   airsusp::metrics::metrics_context_for(setup));
  const auto columns = sweep_columns(plan);
  SweepTable t;
  t.columns = columns;
  EXPECT_EQ(text_of(rows[0].values[column_index(t, "air_spring.stiffness_N_m")]),
            std::to_string(25000.0));
  EXPECT_EQ(text_of(rows[0].values[column_index(t, "system")]), "active");
  EXPECT_EQ(std::get<double>(rows[0].values[column_index(t, "max_abs_body_accel_m_s2")]),
            m.max_abs_body_accel_m_s2);
  EXPECT_EQ(std::get<double>(rows[0].values[column_index(t, "weighted_rms_body_accel_m_s2")]),
            *m.weighted_rms_body_accel_m_s2);
  EXPECT_EQ(std::get<double>(rows[0].values[column_index(t, "max_abs_travel_m")]),
            std::max(m.max_travel_m, -m.min_travel_m));
}

TEST(SweepRun, FourShardsMergedAreTheWholeTableByteForByte) {
  const SweepPlan plan = make_sweep_plan(small_spec());
  SweepOptions options;
  options.threads = 2;
  const SweepTable whole = run_sweep_table(plan, {0, plan.run_count}, options);
  std::vector<SweepTable> shards;
  for (std::uint64_t i : {2u, 0u, 3u, 1u}) {  // in any order
    shards.push_back(run_sweep_table(plan, shard_range(plan.run_count, i, 4), options));
  }
  EXPECT_EQ(sweep_table_csv(merge_sweep_tables(shards)), sweep_table_csv(whole));

  // The same through files, as a cluster's array job would leave them.
  const fs::path dir = fresh_dir("shards");
  write_table(dir / "whole.csv", whole);
  std::vector<fs::path> files;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    files.push_back(dir / csv_name("shard", i));
    write_table(files.back(), shards[i]);
  }
  merge_sweep_csv(files, dir / "merged.csv");
  EXPECT_EQ(slurp(dir / "merged.csv"), slurp(dir / "whole.csv"));
  EXPECT_EQ(slurp(dir / "whole.csv"), sweep_table_csv(whole));
  // Read back, a table writes the same bytes again.
  EXPECT_EQ(sweep_table_csv(read_sweep_csv(dir / "merged.csv")), slurp(dir / "whole.csv"));
}

TEST(SweepRun, TheReorderBufferNeverHoldsMoreThanItsWindow) {
  const SweepPlan plan = make_sweep_plan(small_spec());
  SweepOptions options;
  options.threads = 2;
  options.window_per_thread = 1;
  std::vector<std::uint64_t> order;
  // The sink stalls on the first run: the workers run ahead until the window is full, and
  // no further.
  const SweepStats stats = run_sweep(plan, {0, plan.run_count}, options, [&](const SweepRow& row) {
    if (order.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    order.push_back(row.run);
  });
  EXPECT_EQ(stats.window, 2u);
  EXPECT_EQ(stats.max_buffered_runs, 2u);
  EXPECT_EQ(stats.runs, 12u);
  ASSERT_EQ(order.size(), 12u);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);

  options.window_per_thread = 3;
  EXPECT_LE(run_sweep(plan, {0, plan.run_count}, options, {}).max_buffered_runs, 6u);
}

TEST(SweepRun, APhysicalLimitIsARowWithItsStatusAndReason) {
  // Test 3a with the thesis' spring ends at the actuator limit during the bump (0.581 s).
  SweepSpec spec;
  spec.scenario_yaml = thesis_text("test3a_bump_10cm.yaml");
  spec.overrides = {"systems=active", "duration_s=1.0"};
  spec.vary = {"vehicle.damping_N_s_m=1000,1100"};
  const SweepPlan plan = make_sweep_plan(spec);
  const SweepTable t = run_sweep_table(plan, {0, plan.run_count});
  ASSERT_EQ(t.rows.size(), 2u);
  const auto& row = t.rows[0].values;
  EXPECT_EQ(std::get<std::string>(row[column_index(t, "status")]), "actuator_limit");
  EXPECT_FALSE(std::get<std::string>(row[column_index(t, "reason")]).empty());
  EXPECT_LT(std::get<double>(row[column_index(t, "t_end_s")]), 1.0);
}

// ---------------------------------------------------------------------------------------
// Merging.

class SweepMergeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    plan_ = std::make_unique<SweepPlan>(make_sweep_plan(small_spec()));
    for (std::uint64_t i = 0; i < 4; ++i) {
      shards_.push_back(run_sweep_table(*plan_, shard_range(plan_->run_count, i, 4)));
    }
  }
  static void TearDownTestSuite() {
    shards_.clear();
    plan_.reset();
  }
  static inline std::unique_ptr<SweepPlan> plan_;
  static inline std::vector<SweepTable> shards_;
};

TEST_F(SweepMergeTest, RefusesAMissingShard) {
  EXPECT_EQ(error_of([] {
              merge_sweep_tables({shards_[0], shards_[1], shards_[3]});
            }),
            "sweep-merge: runs 6 to 8 of the 12 are missing: no table given holds them (a shard "
            "not run, or not given?)");
  EXPECT_NE(error_of([] {
              merge_sweep_tables({shards_[0], shards_[1], shards_[2]});
            }).find("runs 9 to 11 of the 12 are missing"),
            std::string::npos);
}

TEST_F(SweepMergeTest, RefusesADuplicateOrOverlappingShard) {
  EXPECT_NE(error_of([] {
              merge_sweep_tables({shards_[0], shards_[1], shards_[1], shards_[2], shards_[3]});
            }).find("both hold runs 3 to 5; give each shard once"),
            std::string::npos);
  // Shards of 3 beside shards of 4.
  const SweepTable third = run_sweep_table(*plan_, shard_range(12, 1, 3));  // runs 4 to 7
  EXPECT_NE(error_of([&] {
              merge_sweep_tables({shards_[0], shards_[1], third, shards_[3]});
            }).find("both hold runs 4 to 5"),
            std::string::npos);
}

TEST_F(SweepMergeTest, RefusesAShardOfAnotherSweep) {
  SweepSpec spec = small_spec();
  spec.overrides.push_back("road.height_m=0.04");
  const SweepPlan other = make_sweep_plan(spec);
  const SweepTable foreign = run_sweep_table(other, shard_range(12, 2, 4));
  const std::string message = error_of([&] {
    merge_sweep_tables({shards_[0], shards_[1], foreign, shards_[3]});
  });
  EXPECT_NE(message.find("from another sweep (fingerprint " + other.fingerprint), std::string::npos)
      << message;
}

TEST_F(SweepMergeTest, FilesAreCheckedToTheirLastRow) {
  const fs::path dir = fresh_dir("merge_files");
  std::vector<fs::path> files;
  for (std::size_t i = 0; i < shards_.size(); ++i) {
    files.push_back(dir / csv_name("s", i));
    write_table(files.back(), shards_[i]);
  }
  // A table cut short: its last row gone.
  std::string text = slurp(files[1]);
  text.erase(text.rfind('\n', text.size() - 2) + 1);
  std::ofstream(files[1], std::ios::binary) << text;
  EXPECT_EQ(error_of([&] { merge_sweep_csv(files, dir / "merged.csv"); }),
            files[1].string() + ": run 5 missing from the table (a table cut short?)");
  EXPECT_FALSE(fs::exists(dir / "merged.csv"));
  // Not a sweep table at all.
  std::ofstream(files[1], std::ios::binary) << "t_s,x\n0,1\n";
  EXPECT_EQ(error_of([&] {
              merge_sweep_csv(files, dir / "merged.csv");
            }).rfind(files[1].string() + ":1: not an airsusp sweep table", 0),
            0u);
  EXPECT_FALSE(fs::exists(dir / "merged.csv"));
}

// ---------------------------------------------------------------------------------------
// The table's text and its report.

TEST(SweepCsv, TextCellsAreQuotedAndReadBackAsTheyWere) {
  SweepTable t;
  t.fingerprint = "0123456789abcdef";
  t.run_count = 1;
  t.range = {0, 1};
  t.columns = {"run", "system", "note", "x", "missing"};
  SweepRow row;
  row.values = {0.0, std::string("active"), std::string("a, \"b\"\nc"), 0.1 + 0.2,
                std::monostate{}};
  t.rows.push_back(row);
  EXPECT_EQ(sweep_csv_line(row), "0,active,\"a, \"\"b\"\" c\",0.30000000000000004,");
  const fs::path dir = fresh_dir("csv");
  write_table(dir / "t.csv", t);
  const SweepTable back = read_sweep_csv(dir / "t.csv");
  EXPECT_EQ(std::get<std::string>(back.rows[0].values[2]), "a, \"b\" c");
  EXPECT_EQ(std::get<double>(back.rows[0].values[3]), 0.1 + 0.2);  // round trip
  EXPECT_TRUE(std::holds_alternative<std::monostate>(back.rows[0].values[4]));
  EXPECT_EQ(sweep_table_csv(back), slurp(dir / "t.csv"));
}

TEST(SweepReportTest, TheParetoFrontHoldsExactlyTheRunsNoOtherBeats) {
  // A hand-made table: (travel, a_w) per run; runs 1 and 3 are beaten (by 0 and 2), run 4
  // equals run 2 and comes later, run 5 did not end ok.
  SweepSpec spec = small_spec();
  spec.vary = {"vehicle.damping_N_s_m=1,2,3,4,5,6"};
  const SweepPlan plan = make_sweep_plan(spec);
  const auto columns = sweep_columns(plan);
  SweepTable t;
  t.columns = columns;
  const double points[][2] = {{0.01, 0.9}, {0.02, 0.95}, {0.03, 0.5},
                              {0.04, 0.6}, {0.03, 0.5},  {0.001, 0.1}};
  const fs::path dir = fresh_dir("report");
  {
    SweepCsvWriter w(dir / "sweep.csv", plan.fingerprint, 6, {0, 6}, columns);
    for (std::uint64_t r = 0; r < 6; ++r) {
      SweepRow row;
      row.run = r;
      row.values.assign(columns.size(), std::monostate{});
      row.values[0] = static_cast<double>(r);
      row.values[1] = std::string("active");
      row.values[2] = static_cast<double>(r + 1);
      row.values[column_index(t, "status")] = std::string(r == 5 ? "actuator_limit" : "ok");
      row.values[column_index(t, "max_abs_body_accel_m_s2")] = 10.0 - static_cast<double>(r);
      row.values[column_index(t, "max_abs_travel_m")] = points[r][0];
      row.values[column_index(t, "weighted_rms_body_accel_m_s2")] = points[r][1];
      w.write(row);
    }
    w.commit();
  }
  const SweepReport report = write_sweep_report(dir, false);
  EXPECT_EQ(report.rows, 6u);
  ASSERT_EQ(report.status_counts.size(), 2u);
  EXPECT_EQ(report.status_counts[0], (std::pair<std::string, std::uint64_t>{"ok", 5}));
  const std::string& md = report.markdown;
  const auto front = md.substr(md.find("Pareto front"));
  EXPECT_NE(front.find("2 runs that no other run beats"), std::string::npos) << md;
  EXPECT_NE(front.find("| 1 | 0 | active |"), std::string::npos) << md;
  EXPECT_NE(front.find("| 2 | 2 | active |"), std::string::npos) << md;
  for (const char* beaten : {"| 1 | active", "| 3 | active", "| 4 | active", "| 5 | active"}) {
    EXPECT_EQ(front.find(beaten), std::string::npos) << beaten << " in " << md;
  }
  // Best by peak among the runs that ended ok: run 4 (10 − 4), not run 5.
  EXPECT_NE(md.find("| lowest peak body acceleration | 4 | active |"), std::string::npos) << md;
  EXPECT_EQ(slurp(dir / "sweep.md"), md);
}

}  // namespace

// ---- Cases: named sets of overrides as one axis ------------------------------------------

namespace {

TEST(SweepCases, AreOneAxisOfNamedSetsVaryingSlowest) {
  SweepSpec spec = small_spec();
  spec.vary = {"vehicle.damping_N_s_m=800,1200"};
  spec.cases = {"nominal:", "heavy:vehicle.sprung_mass_kg=400,air_spring.stiffness_N_m=25000"};
  const SweepPlan plan = make_sweep_plan(spec);
  ASSERT_EQ(plan.axes.size(), 2u);
  EXPECT_EQ(plan.axes[0].key, "case");
  EXPECT_EQ(plan.run_count, 4u);
  // Run 3: the second case, the second damping.
  const std::vector<airsusp::io::Override> o = run_overrides(plan, 3);
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0].path, "vehicle.sprung_mass_kg");
  EXPECT_EQ(o[0].value, "400");
  EXPECT_EQ(o[1].path, "air_spring.stiffness_N_m");
  EXPECT_EQ(o[2].path, "vehicle.damping_N_s_m");
  EXPECT_EQ(o[2].value, "1200");
  EXPECT_EQ(run_overrides(plan, 0).size(), 1u);  // the nominal case sets nothing
  const airsusp::io::Scenario s = run_scenario(plan, 3);
  EXPECT_EQ(s.setup.active.car.sprung_mass_kg, 400.0);
  EXPECT_EQ(s.setup.active.spring.stiffness_N_m, 25000.0);
  // The column holds the case's name.
  const std::vector<std::string> columns = sweep_columns(plan);
  EXPECT_EQ(columns[2], "case");
  const std::vector<SweepRow> rows = run_rows(plan, 2);
  EXPECT_EQ(std::get<std::string>(rows.at(0).values[2]), "heavy");
  // The fingerprint covers what a case sets, not only its name.
  SweepSpec other = spec;
  other.cases[1] = "heavy:vehicle.sprung_mass_kg=410,air_spring.stiffness_N_m=25000";
  EXPECT_NE(make_sweep_plan(other).fingerprint, plan.fingerprint);
}

TEST(SweepCases, MalformedCasesAreRefusedNamingThem) {
  auto message = [](std::vector<std::string> cases, std::vector<std::string> vary = {}) {
    SweepSpec spec = small_spec();
    spec.vary = std::move(vary);
    spec.cases = std::move(cases);
    return error_of([&] { make_sweep_plan(spec); });
  };
  EXPECT_NE(message({"heavy"}).find("--case heavy: no ':' after the name"), std::string::npos);
  EXPECT_NE(message({"a b:x=1"}).find("name 'a b' is not a plain name"), std::string::npos);
  EXPECT_NE(message({"a:", "a:"}).find("name 'a' is given twice"), std::string::npos);
  EXPECT_NE(message({"a:vehicle.sprung_mass_kg=1,vehicle.sprung_mass_kg=2"})
                .find("key vehicle.sprung_mass_kg is set twice"),
            std::string::npos);
  EXPECT_NE(
      message({"a:vehicle.sprung_mass_kg"}).find("'vehicle.sprung_mass_kg' is not key.path=value"),
      std::string::npos);
  EXPECT_NE(message({"a:vehicle.sprung_mass_kg=300"}, {"vehicle.sprung_mass_kg=200,300"})
                .find("key vehicle.sprung_mass_kg is already varied by --vary"),
            std::string::npos);
  // A bad value is the loader's message, naming the case it came from.
  const std::string bad = message({"ok:", "bad:vehicle.sprung_mass_kg=-1"});
  EXPECT_NE(bad.find("--case bad:vehicle.sprung_mass_kg=-1: vehicle.sprung_mass_kg: value -1 is "
                     "out of range"),
            std::string::npos)
      << bad;
}

}  // namespace

namespace {

TEST(SweepDesign, ASweepOverThePlantsBodyMassKeepsOneControllerDesign) {
  // The body mass is a key of the design model: varied, it perturbs the plant and leaves the
  // LQR as designed for the file's car, so every row carries the same fingerprint; varying the
  // design's own mass gives one design per value.
  SweepSpec spec;
  spec.scenario_yaml = thesis_text("test2_bump_5cm.yaml");
  spec.origin = "test2";
  spec.overrides = {"preset=realistic", "systems=active", "duration_s=0.2"};
  spec.vary = {"vehicle.sprung_mass_kg=200,290,450"};
  const SweepPlan plan = make_sweep_plan(spec);
  const SweepTable table = run_sweep_table(plan, {0, plan.run_count});
  const auto column = std::find(table.columns.begin(), table.columns.end(), "design_fingerprint") -
                      table.columns.begin();
  ASSERT_EQ(table.rows.size(), 3u);
  const std::string first = std::get<std::string>(table.rows[0].values[column]);
  EXPECT_EQ(first.size(), 16u);
  for (const SweepRow& row : table.rows) {
    EXPECT_EQ(std::get<std::string>(row.values[column]), first);
  }
  spec.vary = {"design.vehicle.sprung_mass_kg=200,290,450"};
  const SweepPlan designs = make_sweep_plan(spec);
  const SweepTable redesigned = run_sweep_table(designs, {0, designs.run_count});
  std::set<std::string> fingerprints;
  for (const SweepRow& row : redesigned.rows) {
    fingerprints.insert(std::get<std::string>(row.values[column]));
  }
  EXPECT_EQ(fingerprints.size(), 3u);
  EXPECT_EQ(fingerprints.count(first), 1u) << "the file's own car is the 290 kg design";
}

}  // namespace
