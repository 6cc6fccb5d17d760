// The plan: the scenario and the arguments checked, its size refused past --max-runs before
// anything is expanded, its fingerprint, and the overrides and scenario of each run.
#include "plan.hpp"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "airsusp/io/fingerprint.hpp"
#include "airsusp/io/number_text.hpp"
#include "text.hpp"

namespace airsusp::experiments::sweep_detail {

std::vector<std::size_t> grid_indices(const SweepPlan& plan, std::uint64_t run) {
  std::uint64_t g = run / plan.samples;
  std::vector<std::size_t> idx(plan.axes.size());
  for (std::size_t i = plan.axes.size(); i-- > 0;) {
    const std::uint64_t n = plan.axes[i].values.size();
    idx[i] = static_cast<std::size_t>(g % n);
    g /= n;
  }
  return idx;
}

}  // namespace airsusp::experiments::sweep_detail

namespace airsusp::experiments {

using namespace sweep_detail;
using io::Fnv1a;
using io::number_text;

namespace {

/// Run indices stay exact as numbers (2^53) and an axis is not absurdly long.
constexpr std::uint64_t kMaxRuns = std::uint64_t{1} << 53;

/// Replaces the loader's "--set key=value" location with the argument the value came
/// from; when the message is located elsewhere (a check of several keys), prefixes it.
std::string relabel(const std::string& message,
                    const std::vector<std::pair<io::Override, std::string>>& labels,
                    const std::string& context) {
  for (const auto& [o, label] : labels) {
    const std::string prefix = "--set " + o.path + "=" + o.value;
    if (message.rfind(prefix, 0) == 0) return label + message.substr(prefix.size());
  }
  return context.empty() ? message : context + ": " + message;
}

std::string axis_label(const SweepAxis& axis, const std::string& value) {
  return axis.values.size() == 1 ? "--vary " + axis.argument
                                 : fmt::format("--vary {} (value {})", axis.argument, value);
}

std::string distribution_label(const SweepDistribution& d, std::uint64_t sample,
                               const std::string& value) {
  return fmt::format("--distribution {} (sample {} draws {})", d.argument, sample, value);
}

/// The overrides of a run and, for messages, the argument each came from.
std::vector<std::pair<io::Override, std::string>> labelled_overrides(const SweepPlan& plan,
                                                                     std::uint64_t run) {
  std::vector<std::pair<io::Override, std::string>> out;
  const auto idx = grid_indices(plan, run);
  for (std::size_t i = 0; i < plan.axes.size(); ++i) {
    const SweepAxis& axis = plan.axes[i];
    if (!axis.cases.empty()) {
      for (const io::Override& o : axis.cases[idx[i]]) {
        out.push_back({o, "--case " + axis.case_arguments[idx[i]]});
      }
      continue;
    }
    const std::string v = value_text(axis.values[idx[i]]);
    out.push_back({{axis.key, v}, axis_label(axis, v)});
  }
  const std::uint64_t sample = run % plan.samples;
  for (const auto& d : plan.distributions) {
    const std::string v = number_text(sample_value(d, plan.seed, sample));
    out.push_back({{d.key, v}, distribution_label(d, sample, v)});
  }
  return out;
}

io::Scenario load_with(const SweepPlan& plan,
                       const std::vector<std::pair<io::Override, std::string>>& labelled,
                       const std::string& context) {
  std::vector<io::Override> overrides = plan.overrides;
  for (const auto& l : labelled) overrides.push_back(l.first);
  try {
    return io::load_scenario_text(plan.scenario_yaml, plan.origin, plan.base_dir, overrides);
  } catch (const io::ScenarioError& e) {
    throw SweepError(relabel(e.what(), labelled, context));
  }
}

std::string run_context(const SweepPlan& plan, std::uint64_t run,
                        const std::vector<std::pair<io::Override, std::string>>& labelled) {
  std::string inputs;
  for (const auto& l : labelled) {
    inputs += (inputs.empty() ? "" : ", ") + l.first.path + "=" + l.first.value;
  }
  (void)plan;
  return inputs.empty() ? fmt::format("run {}", run) : fmt::format("run {} ({})", run, inputs);
}

std::string fingerprint_of(const SweepPlan& plan) {
  Fnv1a h;
  h.field("airsusp sweep plan v1");
  h.field(plan.scenario_yaml);
  for (const auto& o : plan.overrides) h.field(o.path + "=" + o.value);
  h.field("axes");
  for (const auto& a : plan.axes) {
    h.field(a.key);
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      const auto& v = a.values[i];
      std::string tagged(std::holds_alternative<double>(v) ? "n" : "s");
      tagged += value_text(v);
      h.field(tagged);
      if (!a.cases.empty()) {
        for (const auto& o : a.cases[i]) h.field("=" + o.path + "=" + o.value);
      }
    }
    h.field("end");
  }
  h.field("distributions");
  for (const auto& d : plan.distributions) {
    h.field(d.key);
    h.field(d.kind == DistributionKind::kNormal ? "normal" : "uniform");
    h.field(number_text(d.a));
    h.field(number_text(d.b));
  }
  h.field(fmt::format("samples {} seed {}", plan.samples, plan.seed));
  return fmt::format("{:016x}", h.value());
}

}  // namespace

SweepPlan make_sweep_plan(const SweepSpec& spec) {
  SweepPlan plan;
  if (!spec.scenario_file.empty()) {
    std::ifstream in(spec.scenario_file, std::ios::binary);
    if (!in) {
      throw io::ScenarioError(fmt::format(
          "{}: cannot read the scenario file: {}", spec.scenario_file.string(),
          std::filesystem::exists(spec.scenario_file) ? "permission denied" : "no such file"));
    }
    std::stringstream text;
    text << in.rdbuf();
    plan.scenario_yaml = text.str();
    plan.origin = spec.scenario_file.string();
    plan.base_dir = spec.scenario_file.parent_path();
    if (plan.base_dir.empty()) plan.base_dir = ".";
  } else {
    plan.scenario_yaml = spec.scenario_yaml;
    plan.origin = spec.origin;
    plan.base_dir = spec.base_dir;
  }
  for (const auto& o : spec.overrides) plan.overrides.push_back(io::parse_override(o));
  std::map<std::string, std::string> given;  // key -> argument
  auto claim = [&](const std::string& key, const std::string& argument) {
    const auto [it, fresh] = given.emplace(key, argument);
    if (!fresh) {
      throw SweepError(fmt::format("{}: key {} is already varied by {}; give each key once",
                                   argument, key, it->second));
    }
  };
  if (!spec.cases.empty()) {
    plan.axes.push_back(parse_cases(spec.cases));
    claim("case", "--case");
  }
  for (const auto& v : spec.vary) {
    plan.axes.push_back(parse_vary(v));
    claim(plan.axes.back().key, "--vary " + v);
  }
  for (const auto& d : spec.distributions) {
    plan.distributions.push_back(parse_distribution(d));
    claim(plan.distributions.back().key, "--distribution " + d);
  }
  // A key a case sets may be set by other cases, not by an axis or a distribution as well.
  if (!plan.axes.empty() && !plan.axes.front().cases.empty()) {
    const SweepAxis& cases = plan.axes.front();
    for (std::size_t i = 0; i < cases.cases.size(); ++i) {
      for (const auto& o : cases.cases[i]) {
        const auto it = given.find(o.path);
        if (it != given.end() && it->first != "case") {
          throw SweepError(
              fmt::format("--case {}: key {} is already varied by {}; give each "
                          "key one source",
                          cases.case_arguments[i], o.path, it->second));
        }
      }
    }
  }
  if (spec.samples < 1) throw SweepError("--samples 0: expected a whole number of samples >= 1");
  if (spec.samples > 1 && plan.distributions.empty()) {
    throw SweepError(fmt::format(
        "--samples {}: needs a --distribution key.path=normal(mu,sigma) or uniform(a,b); "
        "without one every sample of a grid point is the same run",
        spec.samples));
  }
  plan.samples = spec.samples;
  plan.seed = spec.seed;
  // The size of the plan, before any run is checked or started: refused past --max-runs.
  if (spec.max_runs < 1 || spec.max_runs > kMaxRuns) {
    throw SweepError(
        fmt::format("--max-runs {}: out of range; accepted [1, {}] runs", spec.max_runs, kMaxRuns));
  }
  double runs = static_cast<double>(plan.samples);  // exact up to 2^53, a size beyond
  std::string factors;
  for (const auto& a : plan.axes) {
    runs *= static_cast<double>(a.values.size());
    factors += fmt::format("{}{} values of {}", factors.empty() ? "" : " x ", a.values.size(),
                           a.cases.empty() ? "--vary " + a.argument : std::string("--case"));
  }
  if (plan.samples > 1 || factors.empty()) {
    factors += fmt::format("{}--samples {}", factors.empty() ? "" : " x ", plan.samples);
  }
  if (runs > static_cast<double>(spec.max_runs)) {
    throw SweepError(fmt::format(
        "the plan has {:.6g} runs ({}), more than --max-runs {}; accepted: at most --max-runs "
        "runs (fewer values or samples, or a larger --max-runs up to {} when that many are "
        "meant; --shard I/N splits them between machines)",
        runs, factors, spec.max_runs, kMaxRuns));
  }
  plan.grid_points = 1;
  for (const auto& a : plan.axes) plan.grid_points *= a.values.size();
  plan.run_count = plan.grid_points * plan.samples;
  plan.fingerprint = fingerprint_of(plan);

  // The overrides with every input at its first value; then each axis value in turn, and
  // each distribution's extremes over all samples.
  const auto first = labelled_overrides(plan, 0);
  load_with(plan, first, run_context(plan, 0, first));
  for (std::size_t i = 0; i < plan.axes.size(); ++i) {
    // The run with axis i at value j and every other axis at its first: its grid index.
    std::uint64_t stride = plan.samples;
    for (std::size_t k = i + 1; k < plan.axes.size(); ++k) stride *= plan.axes[k].values.size();
    // A range's values are checked at its ends and at up to kCheckedPoints between (the
    // loader's limits are intervals), a list's values every one.
    const std::size_t n = plan.axes[i].values.size();
    const bool range = plan.axes[i].cases.empty() &&
                       plan.axes[i].argument.find(':') != std::string::npos &&
                       plan.axes[i].argument.find(',') == std::string::npos;
    constexpr std::size_t kCheckedPoints = 200;
    const std::size_t step = range && n > kCheckedPoints ? (n - 1) / kCheckedPoints : 1;
    for (std::size_t j = 1; j < n; j = (j + step < n - 1 || j == n - 1) ? j + step : n - 1) {
      const auto l = labelled_overrides(plan, j * stride);
      const SweepAxis& axis = plan.axes[i];
      const std::string label = axis.cases.empty() ? axis_label(axis, value_text(axis.values[j]))
                                                   : "--case " + axis.case_arguments[j];
      load_with(plan, l, label);
    }
  }
  const std::size_t first_distribution = first.size() - plan.distributions.size();
  for (std::size_t d = 0; d < plan.distributions.size(); ++d) {
    const SweepDistribution& dist = plan.distributions[d];
    std::uint64_t lowest = 0, highest = 0;
    double lo = sample_value(dist, plan.seed, 0), hi = lo;
    for (std::uint64_t s = 1; s < plan.samples; ++s) {
      const double v = sample_value(dist, plan.seed, s);
      if (v < lo) {
        lo = v;
        lowest = s;
      }
      if (v > hi) {
        hi = v;
        highest = s;
      }
    }
    for (const auto& [s, v] : {std::pair{lowest, lo}, std::pair{highest, hi}}) {
      auto l = first;
      const std::string text = number_text(v);
      l[first_distribution + d] = {{dist.key, text}, distribution_label(dist, s, text)};
      load_with(plan, l, l[first_distribution + d].second);
    }
  }
  return plan;
}

std::vector<io::Override> run_overrides(const SweepPlan& plan, std::uint64_t run) {
  std::vector<io::Override> out;
  for (auto& l : labelled_overrides(plan, run)) out.push_back(std::move(l.first));
  return out;
}

io::Scenario run_scenario(const SweepPlan& plan, std::uint64_t run) {
  if (run >= plan.run_count) {
    throw SweepError(fmt::format("run {}: the sweep has runs 0 to {}", run, plan.run_count - 1));
  }
  const auto labelled = labelled_overrides(plan, run);
  try {
    return load_with(plan, labelled, "");
  } catch (const SweepError& e) {
    // The run and all its inputs first: a combination can fail where no value alone does.
    throw SweepError(run_context(plan, run, labelled) + ": " + e.what());
  }
}

}  // namespace airsusp::experiments
