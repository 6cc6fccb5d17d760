// The sweep's arguments: --vary, --case, --distribution and --shard, each refused with the
// argument, what is wrong and the accepted forms.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "airsusp/experiments/sweep_plan.hpp"
#include "airsusp/io/number_text.hpp"
#include "text.hpp"

namespace airsusp::experiments {

using namespace sweep_detail;

namespace {

constexpr const char* kVaryForms =
    "expected key.path=LIST or key.path=START:STOP:N[:log], e.g. "
    "air_spring.stiffness_N_m=10000:30000:11 or controller.type=lqr,skyhook";
constexpr const char* kDistributionForms =
    "expected key.path=normal(mu,sigma) or key.path=uniform(a,b), e.g. "
    "vehicle.sprung_mass_kg=normal(290,15)";

/// The error of an argument: "--vary TEXT: what is wrong; the accepted forms".
auto failure(const char* option, const std::string& text, const char* forms) {
  return [option, &text, forms](const std::string& what) {
    return SweepError(fmt::format("{} {}: {}; {}", option, text, what, forms));
  };
}

/// The key before the first '=' and the text after it, both trimmed; refused with `fail`
/// when there is no '=' or no key.
template <class Fail>
std::pair<std::string, std::string> key_and_rest(const std::string& text, const Fail& fail) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw fail("no '='");
  std::string key = trim(text.substr(0, eq));
  if (key.empty()) throw fail("no key before '='");
  return {std::move(key), trim(text.substr(eq + 1))};
}

}  // namespace

SweepAxis parse_vary(const std::string& text) {
  const auto fail = failure("--vary", text, kVaryForms);
  SweepAxis axis;
  axis.argument = text;
  std::string values;
  std::tie(axis.key, values) = key_and_rest(text, fail);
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
  const auto fail = failure("--distribution", text, kDistributionForms);
  SweepDistribution d;
  d.argument = text;
  std::string rest;
  std::tie(d.key, rest) = key_and_rest(text, fail);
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

}  // namespace airsusp::experiments
