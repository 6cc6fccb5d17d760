#include "airsusp/io/scenario.hpp"

#include "airsusp/metrics/run_metrics.hpp"

namespace airsusp::io {

metrics::MetricsContext metrics_context(const Scenario& scenario, sim::SuspensionSystem system) {
  metrics::MetricsContext context = metrics::metrics_context_for(scenario.setup_for(system));
  context.stroke_extension_m = scenario.stroke_extension_m;
  context.stroke_compression_m = scenario.stroke_compression_m;
  return context;
}

}  // namespace airsusp::io
