#include "airsusp/experiments/sweep.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "airsusp/experiments/worker_threads.hpp"
#include "airsusp/io/atomic_file.hpp"
#include "airsusp/io/figures.hpp"
#include "airsusp/io/fingerprint.hpp"
#include "airsusp/io/number_text.hpp"
#include "airsusp/metrics/run_metrics.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp::experiments {

using io::number_text;

namespace {

constexpr const char* kVaryForms =
    "expected key.path=LIST or key.path=START:STOP:N[:log], e.g. "
    "air_spring.stiffness_N_m=10000:30000:11 or controller.type=lqr,skyhook";
constexpr const char* kDistributionForms =
    "expected key.path=normal(mu,sigma) or key.path=uniform(a,b), e.g. "
    "vehicle.sprung_mass_kg=normal(290,15)";
constexpr const char* kCommentStart = "# airsusp sweep ";
constexpr const char* kCheckColumn = "check";  ///< the last column: each row's check
/// Run indices stay exact as numbers (2^53) and an axis is not absurdly long.
constexpr std::uint64_t kMaxRuns = std::uint64_t{1} << 53;

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::stringstream stream(s);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!s.empty() && s.back() == separator) parts.emplace_back();
  return parts;
}

std::optional<std::uint64_t> parse_count(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 18) {
    return std::nullopt;
  }
  return std::stoull(s);
}

std::string value_text(const std::variant<double, std::string>& v) {
  return std::holds_alternative<double>(v) ? number_text(std::get<double>(v))
                                           : std::get<std::string>(v);
}

// ---------------------------------------------------------------------------------------
// Counter-based random numbers and a portable normal transform.

/// SplitMix64's finaliser (Steele, Lea and Flood 2014): a bijection of 64-bit words whose
/// output bits each depend on every input bit.
std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

using io::Fnv1a;

std::uint64_t key_hash(const std::string& key) {
  Fnv1a h;
  h.add(key);
  return h.value();
}

/// ln x for finite x > 0 with IEEE arithmetic only: x = m 2^e with m in [√½, √2), then
/// ln m = 2 artanh s = 2 (s + s³/3 + s⁵/5 + …) with s = (m − 1)/(m + 1), |s| ≤ 0.172, and
/// ln 2 split in a high part exact in e·ln2 and a low part.
double portable_log(double x) {
  int e = 0;
  double m = std::frexp(x, &e);  // exact: m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  // Terms to s^29: s2^14 / 29 < 1e-22 for |s| ≤ 0.172.
  double series = 1.0 / 29.0;
  for (int k = 13; k >= 0; --k) series = 1.0 / (2 * k + 1) + s2 * series;
  constexpr double kLn2High = 6.93147180369123816490e-01;  // 32 significant bits
  constexpr double kLn2Low = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  return de * kLn2High + (de * kLn2Low + 2.0 * s * series);
}

}  // namespace

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument(fmt::format("normal_quantile: p = {} is not in (0, 1)", p));
  }
  // Wichura (1988), Algorithm AS 241, PPND16.
  const double q = p - 0.5;
  if (std::fabs(q) <= 0.425) {
    const double r = 0.180625 - q * q;
    const double num = ((((((2.5090809287301226727e+3 * r + 3.3430575583588128105e+4) * r +
                            6.7265770927008700853e+4) *
                               r +
                           4.5921953931549871457e+4) *
                              r +
                          1.3731693765509461125e+4) *
                             r +
                         1.9715909503065514427e+3) *
                            r +
                        1.3314166789178437745e+2) *
                           r +
                       3.3871328727963666080e+0;
    const double den = ((((((5.2264952788528545610e+3 * r + 2.8729085735721942674e+4) * r +
                            3.9307895800092710610e+4) *
                               r +
                           2.1213794301586595867e+4) *
                              r +
                          5.3941960214247511077e+3) *
                             r +
                         6.8718700749205790830e+2) *
                            r +
                        4.2313330701600911252e+1) *
                           r +
                       1.0;
    return q * num / den;
  }
  double r = q < 0.0 ? p : 1.0 - p;
  r = std::sqrt(-portable_log(r));
  double value = 0.0;
  if (r <= 5.0) {
    r -= 1.6;
    const double num = ((((((7.74545014278341407640e-4 * r + 2.27238449892691845833e-2) * r +
                            2.41780725177450611770e-1) *
                               r +
                           1.27045825245236838258e+0) *
                              r +
                          3.64784832476320460504e+0) *
                             r +
                         5.76949722146069140550e+0) *
                            r +
                        4.63033784615654529590e+0) *
                           r +
                       1.42343711074968357734e+0;
    const double den = ((((((1.05075007164441684324e-9 * r + 5.47593808499534494600e-4) * r +
                            1.51986665636164571966e-2) *
                               r +
                           1.48103976427480074590e-1) *
                              r +
                          6.89767334985100004550e-1) *
                             r +
                         1.67638483018380384940e+0) *
                            r +
                        2.05319162663775882187e+0) *
                           r +
                       1.0;
    value = num / den;
  } else {
    r -= 5.0;
    const double num = ((((((2.01033439929228813265e-7 * r + 2.71155556874348757815e-5) * r +
                            1.24266094738807843860e-3) *
                               r +
                           2.65321895265761230930e-2) *
                              r +
                          2.96560571828504891230e-1) *
                             r +
                         1.78482653991729133580e+0) *
                            r +
                        5.46378491116411436990e+0) *
                           r +
                       6.65790464350110377720e+0;
    const double den = ((((((2.04426310338993978564e-15 * r + 1.42151175831644588870e-7) * r +
                            1.84631831751005468180e-5) *
                               r +
                           7.86869131145613259100e-4) *
                              r +
                          1.48753612908506148525e-2) *
                             r +
                         1.36929880922735805310e-1) *
                            r +
                        5.99832206555887937690e-1) *
                           r +
                       1.0;
    value = num / den;
  }
  return q < 0.0 ? -value : value;
}

double sample_uniform(std::uint64_t seed, const std::string& key, std::uint64_t sample) {
  const std::uint64_t bits = splitmix64(splitmix64(splitmix64(seed) ^ key_hash(key)) ^ sample);
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1p-53;
}

double sample_value(const SweepDistribution& d, std::uint64_t seed, std::uint64_t sample) {
  const double u = sample_uniform(seed, d.key, sample);
  if (d.kind == DistributionKind::kUniform) return d.a + (d.b - d.a) * u;
  return d.a + d.b * normal_quantile(u);
}

// ---------------------------------------------------------------------------------------
// Parsing the arguments.

SweepAxis parse_vary(const std::string& text) {
  auto fail = [&](const std::string& what) -> SweepError {
    return SweepError(fmt::format("--vary {}: {}; {}", text, what, kVaryForms));
  };
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw fail("no '='");
  SweepAxis axis;
  axis.argument = text;
  axis.key = trim(text.substr(0, eq));
  if (axis.key.empty()) throw fail("no key before '='");
  const std::string values = trim(text.substr(eq + 1));
  if (values.empty()) throw fail("no values after '='");
  auto add = [&](const std::string& item) {
    if (const auto v = io::parse_number(item, io::Infinity::kRejected)) {
      axis.values.emplace_back(*v);
    } else {
      axis.values.emplace_back(item);
    }
  };
  if (values.find(',') != std::string::npos || values.find(':') == std::string::npos) {
    for (const std::string& raw : split(values, ',')) {
      const std::string item = trim(raw);
      if (item.empty()) throw fail("an empty value in the list");
      add(item);
    }
    return axis;
  }
  const std::vector<std::string> parts = split(values, ':');
  if (parts.size() != 3 && parts.size() != 4) {
    throw fail(fmt::format("a range needs START:STOP:N, not {} part{}", parts.size(),
                           parts.size() == 1 ? "" : "s"));
  }
  const auto start = io::parse_number(trim(parts[0]), io::Infinity::kRejected);
  const auto stop = io::parse_number(trim(parts[1]), io::Infinity::kRejected);
  const auto n = parse_count(trim(parts[2]));
  if (!start) throw fail(fmt::format("START '{}' is not a number", trim(parts[0])));
  if (!stop) throw fail(fmt::format("STOP '{}' is not a number", trim(parts[1])));
  if (!n || *n < 1 || *n > kMaxAxisPoints) {
    throw fail(fmt::format("N '{}' is not a whole number of points in [1, {}]", trim(parts[2]),
                           kMaxAxisPoints));
  }
  const bool log = parts.size() == 4;
  if (log && trim(parts[3]) != "log") {
    throw fail(fmt::format("the fourth part '{}' is not 'log'", trim(parts[3])));
  }
  if (*n == 1 && *start != *stop) throw fail("N = 1 point needs START = STOP");
  if (log && !(*start > 0.0 && *stop > 0.0)) {
    throw fail("a log range needs START > 0 and STOP > 0");
  }
  const std::uint64_t points = *n;
  for (std::uint64_t i = 0; i < points; ++i) {
    double v = *start;
    if (i + 1 == points) {
      v = *stop;
    } else if (i > 0) {
      const double f = static_cast<double>(i) / static_cast<double>(points - 1);
      v = log ? *start * std::pow(*stop / *start, f)
              : *start +
                    (*stop - *start) * static_cast<double>(i) / static_cast<double>(points - 1);
    }
    axis.values.emplace_back(v);
  }
  return axis;
}

SweepAxis parse_cases(const std::vector<std::string>& texts) {
  SweepAxis axis;
  axis.key = "case";
  axis.argument = "--case";
  for (const std::string& text : texts) {
    auto fail = [&](const std::string& what) -> SweepError {
      return SweepError(
          fmt::format("--case {}: {}; expected NAME:key.path=value[,key.path=value...], e.g. "
                      "heavy:vehicle.sprung_mass_kg=450,ecu.delay_samples=1",
                      text, what));
    };
    const auto colon = text.find(':');
    if (colon == std::string::npos) throw fail("no ':' after the name");
    const std::string name = trim(text.substr(0, colon));
    if (name.empty() || name.find_first_not_of(
                            "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") !=
                            std::string::npos) {
      throw fail(fmt::format("name '{}' is not a plain name (letters, digits, _ . -)", name));
    }
    for (const auto& v : axis.values) {
      if (std::get<std::string>(v) == name)
        throw fail(fmt::format("name '{}' is given twice", name));
    }
    std::vector<io::Override> overrides;
    const std::string body = trim(text.substr(colon + 1));
    if (!body.empty()) {
      for (const std::string& raw : split(body, ',')) {
        const std::string item = trim(raw);
        if (item.empty()) throw fail("an empty key=value in the list");
        io::Override o;
        try {
          o = io::parse_override(item);
        } catch (const io::ScenarioError&) {
          throw fail(fmt::format("'{}' is not key.path=value", item));
        }
        o.path = trim(o.path);
        for (const auto& earlier : overrides) {
          if (earlier.path == o.path) throw fail(fmt::format("key {} is set twice", o.path));
        }
        overrides.push_back(o);
      }
    }
    axis.values.emplace_back(name);
    axis.cases.push_back(std::move(overrides));
    axis.case_arguments.push_back(text);
  }
  return axis;
}

SweepDistribution parse_distribution(const std::string& text) {
  auto fail = [&](const std::string& what) -> SweepError {
    return SweepError(fmt::format("--distribution {}: {}; {}", text, what, kDistributionForms));
  };
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw fail("no '='");
  SweepDistribution d;
  d.argument = text;
  d.key = trim(text.substr(0, eq));
  if (d.key.empty()) throw fail("no key before '='");
  const std::string rest = trim(text.substr(eq + 1));
  const auto open = rest.find('(');
  if (open == std::string::npos || rest.back() != ')') {
    throw fail("the distribution is not written name(a,b)");
  }
  const std::string name = trim(rest.substr(0, open));
  if (name == "normal") {
    d.kind = DistributionKind::kNormal;
  } else if (name == "uniform") {
    d.kind = DistributionKind::kUniform;
  } else {
    throw fail(fmt::format("'{}' is not normal or uniform", name));
  }
  const std::vector<std::string> args = split(rest.substr(open + 1, rest.size() - open - 2), ',');
  if (args.size() != 2) {
    throw fail(fmt::format("{} takes 2 numbers, not {}", name, args.size()));
  }
  const auto a = io::parse_number(trim(args[0]), io::Infinity::kRejected);
  const auto b = io::parse_number(trim(args[1]), io::Infinity::kRejected);
  if (!a) throw fail(fmt::format("'{}' is not a number", trim(args[0])));
  if (!b) throw fail(fmt::format("'{}' is not a number", trim(args[1])));
  d.a = *a;
  d.b = *b;
  if (d.kind == DistributionKind::kNormal && d.b < 0.0) {
    throw fail(fmt::format("sigma = {} is negative", d.b));
  }
  if (d.kind == DistributionKind::kUniform && d.b < d.a) {
    throw fail(fmt::format("b = {} is below a = {}", d.b, d.a));
  }
  return d;
}

RunRange shard_range(std::uint64_t run_count, std::uint64_t index, std::uint64_t count) {
  if (count == 0 || index >= count) {
    throw SweepError(fmt::format("shard {} of {}: expected 0 <= index < count", index, count));
  }
  const std::uint64_t base = run_count / count;
  const std::uint64_t extra = run_count % count;
  const std::uint64_t begin = index * base + std::min(index, extra);
  return {begin, begin + base + (index < extra ? 1 : 0)};
}

std::pair<std::uint64_t, std::uint64_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto index =
      slash == std::string::npos ? std::nullopt : parse_count(trim(text.substr(0, slash)));
  const auto count =
      slash == std::string::npos ? std::nullopt : parse_count(trim(text.substr(slash + 1)));
  if (!index || !count || *count == 0 || *index >= *count) {
    throw SweepError(
        fmt::format("--shard {}: expected I/N with 0 <= I < N, e.g. 0/4 for the first of 4 "
                    "shards (Slurm: --array=0-3 and --shard $SLURM_ARRAY_TASK_ID/4)",
                    text));
  }
  return {*index, *count};
}

// ---------------------------------------------------------------------------------------
// The plan.

namespace {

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

/// The grid point of a run, one value index per axis (row-major, the last axis fastest).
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

// ---------------------------------------------------------------------------------------
// Rows.

namespace {

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> columns = {
      "status",
      "t_end_s",
      "max_abs_body_accel_m_s2",
      "rms_body_accel_m_s2",
      "weighted_rms_body_accel_m_s2",
      "crest_factor",
      "vdv_m_s1_75",
      "comfort_band",
      "rms_body_accel_above_20Hz_m_s2",
      "final_window_rms_body_accel_m_s2",
      "final_window_max_abs_u_V",
      "settled",
      "max_travel_m",
      "min_travel_m",
      "max_abs_travel_m",
      "stroke_used_extension",
      "stroke_used_compression",
      "max_abs_roll_deg",
      "max_abs_tyre_force_N",
      "rms_tyre_force_N",
      "max_dynamic_load_ratio",
      "time_lost_contact_s",
      "contact_losses",
      "first_contact_loss_s",
      "u_min_V",
      "u_max_V",
      "time_saturated_s",
      "command_reversals_per_s",
      "limit_cycle_Hz",
      "air_mass_used_kg",
      "air_mass_returned_kg",
      "air_mass_vented_kg",
      "air_mass_from_atmosphere_kg",
      "p_min_bar",
      "p_max_bar",
      "supply_min_bar",
      "compressor_on_s",
      "design_fingerprint",
      "warnings",
      "reason",
  };
  return columns;
}

SweepValue optional_value(const std::optional<double>& v) {
  return v ? SweepValue(*v) : SweepValue(std::monostate{});
}

void add_metrics(std::vector<SweepValue>& out, const metrics::RunMetrics& m) {
  out.emplace_back(m.status);
  out.emplace_back(m.t_end_s);
  out.emplace_back(m.max_abs_body_accel_m_s2);
  out.emplace_back(m.rms_body_accel_m_s2);
  out.push_back(optional_value(m.weighted_rms_body_accel_m_s2));
  out.push_back(optional_value(m.crest_factor));
  out.push_back(optional_value(m.vdv_m_s1_75));
  out.push_back(m.comfort_band ? SweepValue(*m.comfort_band) : SweepValue(std::monostate{}));
  out.push_back(optional_value(m.rms_body_accel_above_20Hz_m_s2));
  out.emplace_back(m.final_window.rms_body_accel_m_s2);
  out.push_back(optional_value(m.final_window.max_abs_u_V));
  out.emplace_back(m.final_window.settled ? 1.0 : 0.0);
  out.emplace_back(m.max_travel_m);
  out.emplace_back(m.min_travel_m);
  out.emplace_back(std::max(m.max_travel_m, -m.min_travel_m));
  out.emplace_back(m.stroke_used_extension);
  out.emplace_back(m.stroke_used_compression);
  out.emplace_back(m.max_abs_roll_deg);
  out.emplace_back(m.max_abs_tyre_force_N);
  out.emplace_back(m.rms_tyre_force_N);
  out.emplace_back(m.max_dynamic_load_ratio);
  out.emplace_back(m.time_lost_contact_s);
  out.emplace_back(static_cast<double>(m.contact_losses));
  out.push_back(optional_value(m.first_contact_loss_s));
  out.push_back(optional_value(m.u_min_V));
  out.push_back(optional_value(m.u_max_V));
  out.push_back(optional_value(m.time_saturated_s));
  out.push_back(optional_value(m.command_reversals_per_s));
  out.push_back(m.limit_cycle ? SweepValue(m.limit_cycle->frequency_Hz)
                              : SweepValue(std::monostate{}));
  out.push_back(optional_value(m.air_mass_used_kg));
  out.push_back(optional_value(m.air_mass_returned_kg));
  out.push_back(optional_value(m.air_mass_vented_kg));
  out.push_back(optional_value(m.air_mass_from_atmosphere_kg));
  out.push_back(optional_value(m.p_min_bar));
  out.push_back(optional_value(m.p_max_bar));
  out.push_back(optional_value(m.supply_min_bar));
  out.push_back(optional_value(m.compressor_on_s));
  out.push_back(m.design_fingerprint ? SweepValue(*m.design_fingerprint)
                                     : SweepValue(std::monostate{}));
  std::string warnings;
  for (const std::string& w : m.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
  out.push_back(warnings.empty() ? SweepValue(std::monostate{}) : SweepValue(warnings));
  out.push_back(m.reason.empty() ? SweepValue(std::monostate{}) : SweepValue(m.reason));
}

}  // namespace

std::vector<std::string> sweep_columns(const SweepPlan& plan) {
  std::vector<std::string> columns = {"run", "system"};
  for (const auto& a : plan.axes) columns.push_back(a.key);
  for (const auto& d : plan.distributions) columns.push_back(d.key);
  columns.insert(columns.end(), metric_columns().begin(), metric_columns().end());
  return columns;
}

std::vector<SweepRow> run_rows(const SweepPlan& plan, std::uint64_t run) {
  const io::Scenario scenario = run_scenario(plan, run);
  const auto idx = grid_indices(plan, run);
  std::vector<SweepValue> inputs;
  for (std::size_t i = 0; i < plan.axes.size(); ++i) {
    std::visit([&](const auto& v) { inputs.emplace_back(v); }, plan.axes[i].values[idx[i]]);
  }
  for (const auto& d : plan.distributions) {
    inputs.emplace_back(sample_value(d, plan.seed, run % plan.samples));
  }
  std::vector<SweepRow> rows;
  for (const auto system : {sim::SuspensionSystem::kPassive, sim::SuspensionSystem::kActive}) {
    if (!scenario.runs(system)) {
      continue;
    }
    const sim::RunResult result = sim::simulate(scenario.setup_for(system));
    const metrics::MetricsContext context = io::metrics_context(scenario, system);
    SweepRow row;
    row.run = run;
    row.values.reserve(2 + inputs.size() + metric_columns().size());
    row.values.emplace_back(static_cast<double>(run));
    row.values.emplace_back(std::string(sim::to_string(system)));
    row.values.insert(row.values.end(), inputs.begin(), inputs.end());
    add_metrics(row.values, metrics::compute_metrics(result, context));
    rows.push_back(std::move(row));
  }
  return rows;
}

// ---------------------------------------------------------------------------------------
// The pool.

void validate_sweep_runs(const SweepPlan& plan, RunRange range, int threads) {
  if (range.end > plan.run_count || range.begin > range.end) {
    throw SweepError(fmt::format("run range [{}, {}): the sweep has runs 0 to {}", range.begin,
                                 range.end, plan.run_count - 1));
  }
  const int n = worker_thread_count(threads, range.size());
  std::mutex mutex;
  std::uint64_t next = range.begin;
  std::uint64_t failed_run = std::numeric_limits<std::uint64_t>::max();
  std::exception_ptr failure;
  auto work = [&] {
    for (;;) {
      std::uint64_t run = 0;
      {
        std::lock_guard lock(mutex);
        // Runs after a failed one need no check: the lowest failure is reported.
        if (next >= range.end || next > failed_run) return;
        run = next++;
      }
      try {
        (void)run_scenario(plan, run);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (run < failed_run) {
          failed_run = run;
          failure = std::current_exception();
        }
      }
    }
  };
  std::vector<std::thread> pool = start_worker_threads(n - 1, work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

SweepStats run_sweep(const SweepPlan& plan, RunRange range, const SweepOptions& options,
                     const SweepSink& sink, const SweepProgressFn& progress) {
  if (range.end > plan.run_count || range.begin > range.end) {
    throw SweepError(fmt::format("run range [{}, {}): the sweep has runs 0 to {}", range.begin,
                                 range.end, plan.run_count - 1));
  }
  if (options.window_per_thread < 1) {
    throw std::invalid_argument("SweepOptions::window_per_thread must be >= 1");
  }
  const auto start = std::chrono::steady_clock::now();
  SweepStats stats;
  stats.threads = worker_thread_count(options.threads, range.size());
  stats.window =
      static_cast<std::size_t>(stats.threads) * static_cast<std::size_t>(options.window_per_thread);

  // The reorder buffer: slot r % window holds run r's rows from when it is done until the
  // sink has taken them. A worker takes run r only while r < next_emit + window, so the
  // buffer never holds more than `window` runs, however many there are.
  std::mutex mutex;
  std::condition_variable room;   // a worker may take a run, or stop
  std::condition_variable ready;  // a run is done, or the pool stops
  std::vector<std::optional<std::vector<SweepRow>>> slots(stats.window);
  std::uint64_t next_claim = range.begin;
  std::uint64_t next_emit = range.begin;
  std::uint64_t done = 0;
  std::size_t buffered = 0;
  bool stop = false;
  std::exception_ptr failure;

  auto worker = [&] {
    for (;;) {
      std::uint64_t run = 0;
      {
        std::unique_lock lock(mutex);
        room.wait(lock, [&] {
          return stop || next_claim >= range.end || next_claim < next_emit + stats.window;
        });
        if (stop || next_claim >= range.end) return;
        run = next_claim++;
      }
      try {
        std::vector<SweepRow> rows = run_rows(plan, run);
        std::lock_guard lock(mutex);
        slots[run % stats.window] = std::move(rows);
        ++done;
        ++buffered;
        stats.max_buffered_runs = std::max(stats.max_buffered_runs, buffered);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        room.notify_all();
      }
      ready.notify_one();
    }
  };

  std::vector<std::thread> pool = start_worker_threads(stats.threads, worker);
  if (pool.empty()) {
    throw SweepError(
        fmt::format("--threads {}: the system would not start a single worker "
                    "thread",
                    stats.threads));
  }
  stats.threads = static_cast<int>(pool.size());
  auto halt = [&] {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    room.notify_all();
    for (auto& t : pool) t.join();
  };

  try {
    std::uint64_t reported = 0;
    std::unique_lock lock(mutex);
    while (next_emit < range.end) {
      ready.wait(lock, [&] { return stop || slots[next_emit % stats.window] || done != reported; });
      if (stop) break;
      if (done != reported && progress) {
        reported = done;
        lock.unlock();
        progress(reported, range.size());
        lock.lock();
      }
      reported = done;
      while (next_emit < range.end && slots[next_emit % stats.window]) {
        std::vector<SweepRow> rows = std::move(*slots[next_emit % stats.window]);
        lock.unlock();
        for (const SweepRow& row : rows) {
          if (sink) sink(row);
          ++stats.rows;
          const auto& status = row.values[2 + plan.axes.size() + plan.distributions.size()];
          if (std::get<std::string>(status) == "solver_failure") ++stats.solver_failures;
        }
        lock.lock();
        slots[next_emit % stats.window].reset();
        --buffered;
        ++next_emit;
        ++stats.runs;
        room.notify_all();
      }
    }
  } catch (...) {
    halt();
    throw;
  }
  halt();
  if (failure) std::rethrow_exception(failure);
  if (progress) progress(range.size(), range.size());
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

SweepTable run_sweep_table(const SweepPlan& plan, RunRange range, const SweepOptions& options,
                           const SweepProgressFn& progress) {
  SweepTable table;
  table.fingerprint = plan.fingerprint;
  table.run_count = plan.run_count;
  table.range = range;
  table.columns = sweep_columns(plan);
  run_sweep(
      plan, range, options, [&](const SweepRow& row) { table.rows.push_back(row); }, progress);
  return table;
}

// ---------------------------------------------------------------------------------------
// CSV.

namespace {

std::string quoted_if_needed(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

std::string cell_text(const SweepValue& v) {
  if (std::holds_alternative<double>(v)) return number_text(std::get<double>(v));
  if (std::holds_alternative<std::string>(v)) return quoted_if_needed(std::get<std::string>(v));
  return "";
}

/// Splits a CSV line into fields, undoing the quoting of quoted_if_needed.
std::optional<std::vector<std::string>> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          fields.back() += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        fields.back() += c;
      }
    } else if (c == '"' && fields.back().empty()) {
      in_quotes = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (in_quotes) return std::nullopt;
  return fields;
}

SweepValue parse_cell(const std::string& text) {
  if (text.empty()) return std::monostate{};
  if (const auto v = io::parse_number(text, io::Infinity::kRejected)) return *v;
  return text;
}

struct CsvHead {
  std::string fingerprint;
  std::uint64_t run_count = 0;
  RunRange range;
  std::string header;  ///< the column line as written
  std::vector<std::string> columns;
};

/// Reads the two first lines of a sweep table.
CsvHead read_head(std::istream& in, const std::string& name) {
  std::string comment, header;
  if (!std::getline(in, comment) || comment.rfind(kCommentStart, 0) != 0) {
    throw SweepError(
        fmt::format("{}:1: not an airsusp sweep table: the first line is not "
                    "'{}fingerprint=... runs=... range=...'",
                    name, kCommentStart));
  }
  CsvHead head;
  std::map<std::string, std::string> fields;
  for (const std::string& item : split(comment.substr(std::strlen(kCommentStart)), ' ')) {
    const auto eq = item.find('=');
    if (eq != std::string::npos) fields[item.substr(0, eq)] = item.substr(eq + 1);
  }
  head.fingerprint = fields["fingerprint"];
  const auto runs = parse_count(fields["runs"]);
  const std::string range = fields["range"];
  const auto colon = range.find(':');
  const auto begin = parse_count(range.substr(0, colon));
  const auto end = colon == std::string::npos ? std::nullopt : parse_count(range.substr(colon + 1));
  const bool readable = head.fingerprint.size() == 16 && runs && begin && end;
  head.run_count = runs.value_or(0);
  head.range = {begin.value_or(0), end.value_or(0)};
  if (!readable || head.range.begin > head.range.end || head.range.end > head.run_count) {
    throw SweepError(
        fmt::format("{}:1: not an airsusp sweep table: cannot read fingerprint, "
                    "runs and range in '{}'",
                    name, comment));
  }
  if (!std::getline(in, header)) {
    throw SweepError(fmt::format("{}:2: the header of column names is missing", name));
  }
  head.header = header;
  head.columns = split(header, ',');
  if (head.columns.size() < 3 || head.columns[0] != "run" || head.columns[1] != "system") {
    throw SweepError(fmt::format("{}:2: the header does not start with run,system", name));
  }
  if (head.columns.back() != kCheckColumn) {
    throw SweepError(fmt::format(
        "{}:2: the header does not end with the row check column '{}' (a table of an older "
        "airsusp, or edited); run the sweep or shard again",
        name, kCheckColumn));
  }
  head.columns.pop_back();
  return head;
}

/// A row's cells, once its check (the last field) matches them; else a SweepError naming
/// the file, line and run.
std::string_view checked_cells(const std::string& line, const std::string& name,
                               std::size_t number) {
  const std::size_t comma = line.rfind(',');
  const std::string_view cells =
      comma == std::string::npos ? std::string_view() : std::string_view(line).substr(0, comma);
  const std::string_view check = comma == std::string::npos
                                     ? std::string_view(line)
                                     : std::string_view(line).substr(comma + 1);
  if (comma == std::string::npos || check != sweep_row_check(cells)) {
    throw SweepError(fmt::format(
        "{}:{}: run {}'s row does not match its check: a value was edited or the row was "
        "damaged; run that shard again instead of editing its table",
        name, number, line.substr(0, line.find(','))));
  }
  return cells;
}

std::string runs_text(std::uint64_t begin, std::uint64_t end) {
  return end - begin == 1 ? fmt::format("run {}", begin)
                          : fmt::format("runs {} to {}", begin, end - 1);
}

/// Checks that the pieces come from one sweep and tile its runs; returns their order.
std::vector<std::size_t> check_tiling(const std::vector<CsvHead>& heads,
                                      const std::vector<std::string>& names) {
  if (heads.empty()) throw SweepError("sweep-merge: no tables given");
  for (std::size_t i = 1; i < heads.size(); ++i) {
    if (heads[i].fingerprint != heads[0].fingerprint || heads[i].run_count != heads[0].run_count) {
      throw SweepError(fmt::format(
          "{}: from another sweep (fingerprint {}, {} runs) than {} (fingerprint {}, {} runs); "
          "merge the shards of one sweep only",
          names[i], heads[i].fingerprint, heads[i].run_count, names[0], heads[0].fingerprint,
          heads[0].run_count));
    }
    if (heads[i].header != heads[0].header) {
      throw SweepError(fmt::format("{}: its columns differ from those of {}", names[i], names[0]));
    }
  }
  std::vector<std::size_t> order(heads.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return heads[a].range.begin < heads[b].range.begin ||
           (heads[a].range.begin == heads[b].range.begin &&
            heads[a].range.end < heads[b].range.end);
  });
  std::uint64_t covered = 0;
  std::size_t last = order.size();  // the piece that covered up to `covered`
  for (std::size_t i : order) {
    const RunRange r = heads[i].range;
    if (r.size() == 0) continue;
    if (r.begin > covered) {
      throw SweepError(
          fmt::format("sweep-merge: {} of the {} are missing: no table given holds "
                      "them (a shard not run, or not given?)",
                      runs_text(covered, r.begin), heads[i].run_count));
    }
    if (r.begin < covered) {
      throw SweepError(fmt::format("sweep-merge: {} and {} both hold {}; give each shard once",
                                   names[last], names[i],
                                   runs_text(r.begin, std::min(covered, r.end))));
    }
    covered = r.end;
    last = i;
  }
  if (covered < heads[0].run_count) {
    throw SweepError(
        fmt::format("sweep-merge: {} of the {} are missing: no table given holds "
                    "them (a shard not run, or not given?)",
                    runs_text(covered, heads[0].run_count), heads[0].run_count));
  }
  return order;
}

/// Checks that the run indices of a table's rows go begin, …, end − 1, each run's rows
/// together (a run has one row per system).
class RunSequence {
 public:
  RunSequence(std::string name, RunRange range) : name_(std::move(name)), range_(range) {}
  void next(std::uint64_t run, const std::string& system, std::size_t line) {
    const std::uint64_t expected_new = started_ ? last_ + 1 : range_.begin;
    if (started_ && run == last_) {
      // A run's rows: one per system, each once.
      if (std::find(systems_.begin(), systems_.end(), system) != systems_.end()) {
        throw SweepError(
            fmt::format("{}:{}: run {} has a second row of system {}; each run "
                        "has one row per system (a row duplicated?)",
                        name_, line, run, system));
      }
      systems_.push_back(system);
      return;
    }
    if (run == expected_new) {
      if (run >= range_.end) {
        throw SweepError(fmt::format("{}:{}: run {} is outside the table's {}", name_, line, run,
                                     runs_text(range_.begin, range_.end)));
      }
      if (started_) end_run(line);
      started_ = true;
      last_ = run;
      systems_.assign(1, system);
      return;
    }
    throw SweepError(
        fmt::format("{}:{}: run {} where run {} was expected", name_, line, run, expected_new));
  }
  /// Every run has as many rows as the first (one per system of the sweep).
  void end_run(std::size_t line) {
    if (systems_per_run_ == 0) {
      systems_per_run_ = systems_.size();
    } else if (systems_.size() != systems_per_run_) {
      const std::string where = line == 0 ? name_ : fmt::format("{}:{}", name_, line);
      throw SweepError(fmt::format("{}: run {} has {} row{} where the runs before it have {}",
                                   where, last_, systems_.size(), systems_.size() == 1 ? "" : "s",
                                   systems_per_run_));
    }
  }
  void finish() {
    if (started_) end_run(0);
    const std::uint64_t held = started_ ? last_ + 1 : range_.begin;
    if (held != range_.end) {
      throw SweepError(fmt::format("{}: {} missing from the table (a table cut short?)", name_,
                                   runs_text(held, range_.end)));
    }
  }

 private:
  std::string name_;
  RunRange range_;
  bool started_ = false;
  std::uint64_t last_ = 0;
  std::vector<std::string> systems_;  ///< of the run `last_`, in order
  std::size_t systems_per_run_ = 0;   ///< of the first run; 0 until the second run starts
};

std::uint64_t row_run(const std::string& line, const std::string& name, std::size_t number) {
  const auto run = parse_count(line.substr(0, line.find(',')));
  if (!run) {
    throw SweepError(fmt::format("{}:{}: the row does not start with a run index", name, number));
  }
  return *run;
}

}  // namespace

std::string sweep_csv_comment(const std::string& fingerprint, std::uint64_t run_count,
                              RunRange range) {
  return fmt::format("{}fingerprint={} runs={} range={}:{}", kCommentStart, fingerprint, run_count,
                     range.begin, range.end);
}

std::string sweep_csv_header(const std::vector<std::string>& columns) {
  std::string out;
  for (const auto& c : columns) out += (out.empty() ? "" : ",") + c;
  return out + "," + kCheckColumn;
}

std::string sweep_row_check(std::string_view cells) {
  io::Fnv1a h;
  h.field("airsusp sweep row v1");
  h.add(cells);
  return fmt::format("{:016x}", h.value());
}

std::string sweep_csv_line(const SweepRow& row) {
  std::string out = std::to_string(row.run);
  for (std::size_t i = 1; i < row.values.size(); ++i) {
    out += ',';
    out += cell_text(row.values[i]);
  }
  return out;
}

std::string sweep_table_csv(const SweepTable& table) {
  std::string out = sweep_csv_comment(table.fingerprint, table.run_count, table.range) + "\n" +
                    sweep_csv_header(table.columns) + "\n";
  for (const auto& row : table.rows) {
    const std::string cells = sweep_csv_line(row);
    out += cells + "," + sweep_row_check(cells) + "\n";
  }
  return out;
}

SweepTable read_sweep_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SweepError(fmt::format("{}: cannot read the table", path.string()));
  const CsvHead head = read_head(in, path.string());
  SweepTable table;
  table.fingerprint = head.fingerprint;
  table.run_count = head.run_count;
  table.range = head.range;
  table.columns = head.columns;
  RunSequence sequence(path.string(), head.range);
  std::string line;
  for (std::size_t number = 3; std::getline(in, line); ++number) {
    const auto fields = split_csv(std::string(checked_cells(line, path.string(), number)));
    if (!fields || fields->size() != table.columns.size()) {
      throw SweepError(fmt::format("{}:{}: the row does not have the {} columns of the header",
                                   path.string(), number, table.columns.size() + 1));
    }
    SweepRow row;
    row.run = row_run(line, path.string(), number);
    sequence.next(row.run, (*fields)[1], number);
    for (const auto& f : *fields) row.values.push_back(parse_cell(f));
    table.rows.push_back(std::move(row));
  }
  sequence.finish();
  return table;
}

struct SweepCsvWriter::File {
  File(const std::filesystem::path& path, std::string fp)
      : file(path), fingerprint(std::move(fp)) {}
  io::TemporaryFile file;
  std::string fingerprint;
  bool committed = false;
  void line(const std::string& text) {
    file.write(text);
    file.write("\n");
  }
};

SweepCsvWriter::SweepCsvWriter(const std::filesystem::path& path, const std::string& fingerprint,
                               std::uint64_t run_count, RunRange range,
                               const std::vector<std::string>& columns)
    : file_(std::make_unique<File>(path, fingerprint)) {
  file_->line(sweep_csv_comment(fingerprint, run_count, range));
  file_->line(sweep_csv_header(columns));
}

// The temporary is removed by io::TemporaryFile when the table was not committed.
SweepCsvWriter::~SweepCsvWriter() = default;

void SweepCsvWriter::write(const SweepRow& row) {
  const std::string cells = sweep_csv_line(row);
  write_line(cells + "," + sweep_row_check(cells));
}

void SweepCsvWriter::write_line(const std::string& csv_line) {
  if (file_->committed) throw std::logic_error("SweepCsvWriter: written after commit");
  file_->line(csv_line);
}

void SweepCsvWriter::commit() {
  if (file_->committed) throw std::logic_error("SweepCsvWriter: committed twice");
  file_->committed = true;
  file_->file.commit();
}

SweepTable merge_sweep_tables(const std::vector<SweepTable>& shards) {
  std::vector<CsvHead> heads;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    CsvHead h;
    h.fingerprint = shards[i].fingerprint;
    h.run_count = shards[i].run_count;
    h.range = shards[i].range;
    h.columns = shards[i].columns;
    h.header = sweep_csv_header(shards[i].columns);
    heads.push_back(std::move(h));
    names.push_back(
        fmt::format("table {} ({})", i, runs_text(shards[i].range.begin, shards[i].range.end)));
  }
  const auto order = check_tiling(heads, names);
  SweepTable merged;
  merged.fingerprint = heads[0].fingerprint;
  merged.run_count = heads[0].run_count;
  merged.range = {0, merged.run_count};
  merged.columns = heads[0].columns;
  for (std::size_t i : order) {
    RunSequence sequence(names[i], shards[i].range);
    std::size_t number = 0;
    for (const SweepRow& row : shards[i].rows) {
      const auto* system =
          row.values.size() > 1 ? std::get_if<std::string>(&row.values[1]) : nullptr;
      sequence.next(row.run, system != nullptr ? *system : std::string(), ++number);
      merged.rows.push_back(row);
    }
    sequence.finish();
  }
  return merged;
}

void merge_sweep_csv(const std::vector<std::filesystem::path>& inputs,
                     const std::filesystem::path& output) {
  std::vector<CsvHead> heads;
  std::vector<std::string> names;
  for (const auto& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SweepError(fmt::format("{}: cannot read the table", path.string()));
    heads.push_back(read_head(in, path.string()));
    names.push_back(path.string());
  }
  const auto order = check_tiling(heads, names);
  SweepCsvWriter out(output, heads[0].fingerprint, heads[0].run_count, {0, heads[0].run_count},
                     heads[0].columns);
  for (std::size_t i : order) {
    std::ifstream in(inputs[i], std::ios::binary);
    (void)read_head(in, names[i]);
    RunSequence sequence(names[i], heads[i].range);
    std::string line;
    for (std::size_t number = 3; std::getline(in, line); ++number) {
      const auto fields = split_csv(std::string(checked_cells(line, names[i], number)));
      if (!fields || fields->size() != heads[i].columns.size()) {
        throw SweepError(fmt::format("{}:{}: the row does not have the {} columns of the header",
                                     names[i], number, heads[i].columns.size() + 1));
      }
      sequence.next(row_run(line, names[i], number), (*fields)[1], number);
      out.write_line(line);
    }
    sequence.finish();
  }
  out.commit();
}

// ---------------------------------------------------------------------------------------
// The report: sweep.md and the figures, read back from sweep.csv.

namespace {

/// A run as the report names it.
struct RunRef {
  std::string run;
  std::string system;
  std::string inputs;  ///< "key=value, ..."
  double peak = 0.0;
  double a_w = std::numeric_limits<double>::quiet_NaN();
  double travel = 0.0;
};

/// The runs no other run beats in both a_w and travel, kept as rows arrive (sorted by
/// travel, a_w falling); a run equal to one kept is left out, so the first one stays.
class ParetoFront {
 public:
  void add(const RunRef& r) {
    auto it = front_.upper_bound(r.travel);
    if (it != front_.begin()) {
      auto previous = std::prev(it);
      if (previous->second.a_w <= r.a_w) return;  // beaten or equalled
      if (previous->first == r.travel) front_.erase(previous);
    }
    it = front_.emplace(r.travel, r).first;
    for (++it; it != front_.end() && it->second.a_w >= r.a_w;) it = front_.erase(it);
  }
  const std::map<double, RunRef>& points() const { return front_; }

 private:
  std::map<double, RunRef> front_;
};

std::string safe_name(const std::string& key) {
  std::string out = key;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  return out;
}

/// A CSV data file for gnuplot, written whole or not at all.
class DataFile {
 public:
  DataFile(std::filesystem::path path, const std::string& header) : file_(std::move(path)) {
    text_ = header + "\n";
  }
  void line(const std::string& s) {
    text_ += s;
    text_ += '\n';
    // Written out in pieces, so a long sweep's data never sits in memory whole.
    if (text_.size() > (1u << 20)) flush();
  }
  void commit() {
    flush();
    file_.commit();
  }

 private:
  void flush() {
    file_.write(text_);
    text_.clear();
  }
  io::TemporaryFile file_;
  std::string text_;
};

/// A key as a gnuplot axis label: enhanced text reads '_' as a subscript unless escaped.
std::string axis_text(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') {
      out += '\\';
    }
    out += c;
  }
  return out;
}

std::string fixed(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("–");
}

}  // namespace

SweepReport write_sweep_report(const std::filesystem::path& out_dir, bool figures) {
  const std::filesystem::path csv = out_dir / "sweep.csv";
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + csv.string());
  const CsvHead head = read_head(in, csv.string());
  const auto column = [&](const std::string& name) {
    const auto it = std::find(head.columns.begin(), head.columns.end(), name);
    if (it == head.columns.end()) {
      throw SweepError(fmt::format("{}:2: no column {}", csv.string(), name));
    }
    return static_cast<std::size_t>(it - head.columns.begin());
  };
  const std::size_t status_col = column("status");
  const std::size_t peak_col = column("max_abs_body_accel_m_s2");
  const std::size_t a_w_col = column("weighted_rms_body_accel_m_s2");
  const std::size_t travel_col = column("max_abs_travel_m");
  const std::size_t reason_col = column("reason");
  std::vector<std::string> inputs(head.columns.begin() + 2,
                                  head.columns.begin() + static_cast<long>(status_col));
  std::vector<bool> numeric(inputs.size(), true);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> lowest(inputs.size(), kInf), highest(inputs.size(), -kInf);
  std::vector<std::set<std::string>> texts(inputs.size());  // of non-numeric inputs, up to 10

  SweepReport report;
  std::map<std::string, std::uint64_t> counts;
  std::optional<RunRef> best_peak, best_a_w, best_travel;
  ParetoFront front;
  std::map<std::string, std::unique_ptr<DataFile>> data;  // per system
  std::string data_header = "run";
  for (const auto& k : inputs) data_header += "," + k;
  data_header += ",max_abs_body_accel_m_s2,weighted_rms_body_accel_m_s2,max_abs_travel_m";
  std::map<std::string, std::string> first_failure;  // status -> an example reason
  const std::filesystem::path figure_dir = out_dir / "figures";

  std::string line;
  for (std::size_t number = 3; std::getline(in, line); ++number) {
    const auto fields = split_csv(std::string(checked_cells(line, csv.string(), number)));
    if (!fields || fields->size() != head.columns.size()) {
      throw SweepError(fmt::format("{}:{}: the row does not have the {} columns of the header",
                                   csv.string(), number, head.columns.size() + 1));
    }
    const auto& f = *fields;
    ++report.rows;
    const std::string& status = f[status_col];
    if (counts[status]++ == 0) report.status_counts.emplace_back(status, 0);
    if (status != "ok" && !first_failure.count(status)) {
      first_failure[status] = fmt::format("run {}: {}", f[0], f[reason_col]);
    }
    RunRef r;
    r.run = f[0];
    r.system = f[1];
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      r.inputs += (i ? ", " : "") + inputs[i] + "=" + f[2 + i];
      const auto v = io::parse_number(f[2 + i], io::Infinity::kRejected);
      if (v) {
        lowest[i] = std::min(lowest[i], *v);
        highest[i] = std::max(highest[i], *v);
      } else {
        numeric[i] = false;
        if (texts[i].size() < 10) texts[i].insert(f[2 + i]);
      }
    }
    if (status != "ok") continue;
    r.peak = io::parse_number(f[peak_col], io::Infinity::kRejected).value_or(std::nan(""));
    r.a_w = io::parse_number(f[a_w_col], io::Infinity::kRejected).value_or(std::nan(""));
    r.travel = io::parse_number(f[travel_col], io::Infinity::kRejected).value_or(std::nan(""));
    if (!best_peak || r.peak < best_peak->peak) best_peak = r;
    if (std::isfinite(r.a_w) && (!best_a_w || r.a_w < best_a_w->a_w)) best_a_w = r;
    if (!best_travel || r.travel < best_travel->travel) best_travel = r;
    if (std::isfinite(r.a_w) && std::isfinite(r.travel)) front.add(r);
    if (figures) {
      auto& file = data[r.system];
      if (!file) {
        std::filesystem::create_directories(figure_dir);
        file = std::make_unique<DataFile>(figure_dir / ("sweep_" + safe_name(r.system) + ".csv"),
                                          data_header);
      }
      std::string row = f[0];
      for (std::size_t i = 0; i < inputs.size(); ++i) row += "," + f[2 + i];
      row += "," + f[peak_col] + "," + f[a_w_col] + "," + f[travel_col];
      file->line(row);
    }
  }
  for (auto& [status, n] : report.status_counts) n = counts[status];

  // sweep.md
  fmt::memory_buffer md;
  auto add = [&](const std::string& s) { fmt::format_to(std::back_inserter(md), "{}\n", s); };
  add("# Sweep");
  add("");
  add(fmt::format(
      "Fingerprint `{}`: {} of {} runs, {} rows. Table: `sweep.csv` (one row per run "
      "and system; read it with `pandas.read_csv('sweep.csv', skiprows=1)`).",
      head.fingerprint, runs_text(head.range.begin, head.range.end), head.run_count, report.rows));
  add("");
  if (!inputs.empty()) {
    add("| input | values |");
    add("|---|---|");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      std::string values;
      if (numeric[i] && std::isfinite(lowest[i])) {
        values = fmt::format("{} … {}", number_text(lowest[i]), number_text(highest[i]));
      } else {
        for (const auto& t : texts[i]) values += (values.empty() ? "" : ", ") + t;
      }
      add(fmt::format("| {} | {} |", inputs[i], values));
    }
    add("");
  }
  std::string ends;
  for (const auto& [status, n] : report.status_counts) {
    ends += (ends.empty() ? "" : ", ") + fmt::format("{} {}", n, status);
  }
  add("Ends: " + (ends.empty() ? std::string("no rows") : ends) + ".");
  for (const auto& [status, example] : first_failure) {
    add(fmt::format("- first `{}`: {}", status, example));
  }
  add("");
  const auto table_row = [&](const std::string& what, const RunRef& r) {
    add(fmt::format("| {} | {} | {} | {} | {} | {} | {} |", what, r.run, r.system,
                    r.inputs.empty() ? "–" : r.inputs, fixed(r.peak, 4), fixed(r.a_w, 4),
                    fixed(r.travel, 5)));
  };
  if (best_peak) {
    add("Best runs among those that ended ok:");
    add("");
    add("| best by | run | system | inputs | peak accel [m/s²] | a_w [m/s²] | max travel [m] |");
    add("|---|---|---|---|---|---|---|");
    table_row("lowest peak body acceleration", *best_peak);
    if (best_a_w) table_row("lowest a_w (ISO 2631-1 Wk)", *best_a_w);
    table_row("least max |travel|", *best_travel);
    add("");
  }
  if (!front.points().empty()) {
    constexpr std::size_t kShown = 20;
    add(fmt::format(
        "Pareto front of comfort against travel: {} run{} that no other run beats in "
        "both a_w and max |travel|{}:",
        front.points().size(), front.points().size() == 1 ? "" : "s",
        front.points().size() > kShown ? fmt::format(" (the first {} by travel)", kShown) : ""));
    add("");
    add("| point | run | system | inputs | peak accel [m/s²] | a_w [m/s²] | max travel [m] |");
    add("|---|---|---|---|---|---|---|");
    std::size_t shown = 0;
    for (const auto& [travel, r] : front.points()) {
      if (shown++ == kShown) break;
      table_row(std::to_string(shown), r);
    }
    add("");
  }

  if (figures && !data.empty()) {
    std::vector<io::Figure> list;
    const int peak_data = static_cast<int>(inputs.size()) + 2;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (!numeric[i]) continue;
      const struct {
        const char* suffix;
        const char* what;
        const char* label;
        int column;
      } metrics_shown[] = {
          {"peak_accel", "peak body acceleration", "peak |body acceleration| [m/s^2]", peak_data},
          {"a_w", "a_w", "Wk-weighted RMS body acceleration a_w [m/s^2]", peak_data + 1},
          {"max_travel", "max |travel|", "max |suspension travel| [m]", peak_data + 2},
      };
      for (const auto& m : metrics_shown) {
        io::Figure fig{safe_name(inputs[i]) + "_" + m.suffix + ".svg",
                       fmt::format("Sweep: {} against {} (runs ended ok)", m.what, inputs[i]),
                       axis_text(inputs[i]),
                       m.label,
                       {}};
        for (const auto& [system, file] : data) {
          io::Series s;
          s.label = system;
          s.csv = figure_dir / ("sweep_" + safe_name(system) + ".csv");
          s.x_column = static_cast<int>(i) + 2;
          s.y_column = m.column;
          s.points = true;
          fig.series.push_back(s);
        }
        list.push_back(std::move(fig));
      }
    }
    io::Figure pareto{"comfort_vs_travel.svg",
                      "Sweep: comfort against travel, Pareto front highlighted (runs ended ok)",
                      "max |suspension travel| [m]",
                      "Wk-weighted RMS body acceleration a_w [m/s^2]",
                      {}};
    for (const auto& [system, file] : data) {
      io::Series s;
      s.label = system + " runs";
      s.csv = figure_dir / ("sweep_" + safe_name(system) + ".csv");
      s.x_column = peak_data + 2;
      s.y_column = peak_data + 1;
      s.points = true;
      pareto.series.push_back(s);
    }
    DataFile front_file(figure_dir / "pareto_front.csv", "max_abs_travel_m,a_w_m_s2,run");
    for (const auto& [travel, r] : front.points()) {
      front_file.line(fmt::format("{},{},{}", number_text(r.travel), number_text(r.a_w), r.run));
    }
    front_file.commit();
    io::Series line_series;
    line_series.label = "Pareto front";
    line_series.csv = figure_dir / "pareto_front.csv";
    line_series.x_column = 1;
    line_series.y_column = 2;
    pareto.series.push_back(line_series);
    list.push_back(std::move(pareto));
    for (auto& [system, file] : data) file->commit();
    io::render_figures(list, figure_dir);
    add("Figures:");
    add("");
    for (const auto& fig : list) {
      report.figure_files.push_back("figures/" + fig.file_name);
      add(fmt::format("- [{}](figures/{})", fig.title, fig.file_name));
    }
  }
  report.markdown = fmt::to_string(md);
  io::write_file_atomically(out_dir / "sweep.md", report.markdown);
  return report;
}

}  // namespace airsusp::experiments
