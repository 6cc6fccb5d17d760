#include "airsusp/physics/bump_stop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "airsusp/physics/interpolation.hpp"

namespace airsusp::physics {
namespace {

using detail::format_number;

[[noreturn]] void reject(const std::string& name, double value, const std::string& range) {
  throw std::invalid_argument("BumpStopParams." + name + " = " + format_number(value) +
                              " is out of range; expected " + range);
}

/// Coefficients of F_el = a δ² + b δ³ on [0, w] (see bump_stop.hpp).
struct EngagementCubic {
  double a;
  double b;
};

EngagementCubic engagement_cubic(const BumpStopParams& p) {
  const double w = p.engagement_m;
  const double force_w = p.stiffness_N_m * w + p.progressive_N_m3 * w * w * w;
  const double slope_w = p.stiffness_N_m + 3.0 * p.progressive_N_m3 * w * w;
  return {(3.0 * force_w - slope_w * w) / (w * w), (slope_w * w - 2.0 * force_w) / (w * w * w)};
}

/// Engagement fraction g(δ): smoothstep over [0, w], 1 beyond (a step for w = 0).
double engagement_fraction(const BumpStopParams& p, double delta) {
  if (delta <= 0.0) return 0.0;
  if (delta >= p.engagement_m) return 1.0;
  const double s = delta / p.engagement_m;
  return s * s * (3.0 - 2.0 * s);
}

/// dg/dδ: 6 s (1 − s) / w on the engagement, 0 elsewhere (the branches of engagement_fraction).
double engagement_fraction_slope(const BumpStopParams& p, double delta) {
  if (delta <= 0.0 || delta >= p.engagement_m) return 0.0;
  const double s = delta / p.engagement_m;
  return 6.0 * s * (1.0 - s) / p.engagement_m;
}

/// Penetrations into the extension and compression stops [m] (≤ 0: no contact).
double extension_penetration(const BumpStopParams& p, double travel_m) {
  return travel_m - p.extension_clearance_m;
}
double compression_penetration(const BumpStopParams& p, double travel_m) {
  return -travel_m - p.compression_clearance_m;
}

double elastic_energy(const BumpStopParams& p, double delta) {
  if (delta <= 0.0) return 0.0;
  const double k = p.stiffness_N_m;
  const double k3 = p.progressive_N_m3;
  // ∫ (k δ + k3 δ³) dδ, and ∫ (a δ² + b δ³) dδ over the engagement.
  const auto bare = [&](double d) { return 0.5 * k * d * d + 0.25 * k3 * d * d * d * d; };
  const double w = p.engagement_m;
  if (w <= 0.0) return bare(delta);
  const EngagementCubic c = engagement_cubic(p);
  const auto cubic = [&](double d) { return c.a * d * d * d / 3.0 + c.b * d * d * d * d / 4.0; };
  if (delta <= w) return cubic(delta);
  return cubic(w) + bare(delta) - bare(w);
}

}  // namespace

void validate_bump_stop_params(const BumpStopParams& p) {
  const auto non_negative = [](const char* name, double value, const char* unit) {
    if (!std::isfinite(value) || value < 0.0) {
      reject(name, value, std::string("a finite value >= 0 ") + unit);
    }
  };
  non_negative("extension_clearance_m", p.extension_clearance_m, "m");
  non_negative("compression_clearance_m", p.compression_clearance_m, "m");
  non_negative("stiffness_N_m", p.stiffness_N_m, "N/m");
  non_negative("progressive_N_m3", p.progressive_N_m3, "N/m^3");
  non_negative("damping_N_s_m", p.damping_N_s_m, "N s/m");
  non_negative("engagement_m", p.engagement_m, "m");
}

double bump_stop_elastic_force_N(const BumpStopParams& p, double delta) {
  if (delta <= 0.0) return 0.0;
  if (delta < p.engagement_m) {
    const EngagementCubic c = engagement_cubic(p);
    return (c.a + c.b * delta) * delta * delta;
  }
  return (p.stiffness_N_m + p.progressive_N_m3 * delta * delta) * delta;
}

double bump_stop_force_N(const BumpStopParams& p, double travel_m, double travel_rate_m_s) {
  const double extension = extension_penetration(p, travel_m);
  if (extension > 0.0) {
    return -bump_stop_elastic_force_N(p, extension) -
           p.damping_N_s_m * engagement_fraction(p, extension) * travel_rate_m_s;
  }
  const double compression = compression_penetration(p, travel_m);
  if (compression > 0.0) {
    return bump_stop_elastic_force_N(p, compression) -
           p.damping_N_s_m * engagement_fraction(p, compression) * travel_rate_m_s;
  }
  return 0.0;
}

double bump_stop_elastic_stiffness_N_m(const BumpStopParams& p, double delta) {
  if (delta <= 0.0) return 0.0;
  if (delta < p.engagement_m) {
    const EngagementCubic c = engagement_cubic(p);
    return (2.0 * c.a + 3.0 * c.b * delta) * delta;
  }
  return p.stiffness_N_m + 3.0 * p.progressive_N_m3 * delta * delta;
}

BumpStopForceDerivatives bump_stop_force_derivatives(const BumpStopParams& p, double travel_m,
                                                     double travel_rate_m_s) {
  const double extension = extension_penetration(p, travel_m);
  if (extension > 0.0) {
    // dδ/dζ = +1.
    return {-bump_stop_elastic_stiffness_N_m(p, extension) -
                p.damping_N_s_m * engagement_fraction_slope(p, extension) * travel_rate_m_s,
            -p.damping_N_s_m * engagement_fraction(p, extension)};
  }
  const double compression = compression_penetration(p, travel_m);
  if (compression > 0.0) {
    // dδ/dζ = −1.
    return {-bump_stop_elastic_stiffness_N_m(p, compression) +
                p.damping_N_s_m * engagement_fraction_slope(p, compression) * travel_rate_m_s,
            -p.damping_N_s_m * engagement_fraction(p, compression)};
  }
  return {};
}

double bump_stop_energy_J(const BumpStopParams& p, double travel_m) {
  return elastic_energy(p, extension_penetration(p, travel_m)) +
         elastic_energy(p, compression_penetration(p, travel_m));
}

}  // namespace airsusp::physics
