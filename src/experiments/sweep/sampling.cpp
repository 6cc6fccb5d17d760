// Counter-based random numbers and a portable normal transform: each sampled value depends
// only on (seed, sample index, key), the same with any standard library.
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "airsusp/experiments/sweep_plan.hpp"
#include "airsusp/io/fingerprint.hpp"

namespace airsusp::experiments {

namespace {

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

}  // namespace airsusp::experiments
