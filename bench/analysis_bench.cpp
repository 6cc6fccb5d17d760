// The design and analysis a controller study repeats: the LQR designed on the realistic
// preset's plant with its spool (Van Loan discretisation and the doubling algorithm), that
// design with a predictor for 2 samples of delay, and `airsusp margins` (both valve sides
// linearised, poles, and the frequency-response search) for each sampled controller and for
// a loop 20 samples late.

#include <benchmark/benchmark.h>

#include <string>

#include "airsusp/analysis/margins.hpp"
#include "airsusp/control/lqr.hpp"
#include "test2_traces.hpp"

namespace {

void lqr_design(benchmark::State& state, int delay_samples) {
  const airsusp::io::Scenario scenario = airsusp::bench::test2_scenario({{"preset", "realistic"}});
  airsusp::control::DesignModel design = airsusp::sim::design_model_of(scenario.setup);
  design.delay_samples = delay_samples;
  for (auto _ : state) {
    const airsusp::control::LqrDesign d = airsusp::control::design_lqr(
        design, scenario.setup.controller.params<airsusp::control::LqrParams>("lqr").weights);
    benchmark::DoNotOptimize(d.k);
  }
}

void margins(benchmark::State& state, std::string controller, int delay_samples) {
  const airsusp::io::Scenario scenario =
      airsusp::bench::test2_scenario({{"preset", "realistic"},
                                      {"controller.type", controller},
                                      {"ecu.delay_samples", std::to_string(delay_samples)}});
  const airsusp::sim::RunSetup setup = scenario.setup_for(airsusp::sim::SuspensionSystem::kActive);
  for (auto _ : state) {
    const airsusp::analysis::MarginsReport r = airsusp::analysis::margins_report(setup);
    benchmark::DoNotOptimize(r.worst.disk_margin);
  }
}

const bool registered = [] {
  benchmark::RegisterBenchmark("lqr_design/spool", lqr_design, 0)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("lqr_design/spool_delay2", lqr_design, 2)
      ->Unit(benchmark::kMicrosecond);
  for (const char* c : {"lqr", "skyhook", "limited_backstepping"}) {
    benchmark::RegisterBenchmark((std::string("margins/") + c).c_str(), margins, c, 0)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("margins/lqr_delay20", margins, "lqr", 20)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
