#include "airsusp/physics/reservoir.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "airsusp/physics/gas.hpp"
#include "airsusp/physics/interpolation.hpp"

namespace airsusp::physics {
namespace {

using detail::format_number;

[[noreturn]] void reject(const std::string& name, double value, const std::string& range) {
  throw std::invalid_argument("ReservoirParams." + name + " = " + format_number(value) +
                              " is out of range; expected " + range);
}

}  // namespace

void validate_reservoir_params(const ReservoirParams& p) {
  if (!std::isfinite(p.volume_m3) || p.volume_m3 <= 0.0) {
    reject("volume_m3", p.volume_m3, "a finite volume > 0 m^3");
  }
  if (!std::isfinite(p.initial_pressure_Pa) || p.initial_pressure_Pa <= 0.0) {
    reject("initial_pressure_Pa", p.initial_pressure_Pa, "a finite absolute pressure > 0 Pa");
  }
  if (!std::isfinite(p.compressor_flow_kg_s) || p.compressor_flow_kg_s < 0.0) {
    reject("compressor_flow_kg_s", p.compressor_flow_kg_s, "a finite mass flow >= 0 kg/s");
  }
  if (!std::isfinite(p.cut_in_Pa) || p.cut_in_Pa <= 0.0) {
    reject("cut_in_Pa", p.cut_in_Pa, "a finite absolute pressure > 0 Pa");
  }
  if (!std::isfinite(p.cut_out_Pa) || p.cut_out_Pa <= p.cut_in_Pa) {
    reject("cut_out_Pa", p.cut_out_Pa,
           "a finite absolute pressure > cut_in_Pa = " + format_number(p.cut_in_Pa) + " Pa");
  }
}

double reservoir_pressure_rate_Pa_s(const ReservoirParams& p, const GasParams& gas,
                                    double /*pressure_Pa*/, double mass_flow_out_kg_s,
                                    bool compressor_on) {
  const double compressor_kg_s = compressor_on ? p.compressor_flow_kg_s : 0.0;
  return gas.polytropic_exponent * gas.gas_constant_J_kgK * gas.temperature_K / p.volume_m3 *
         (compressor_kg_s - mass_flow_out_kg_s);
}

double reservoir_rate_per_flow_Pa_kg(const ReservoirParams& p, const GasParams& gas) {
  return -gas.polytropic_exponent * gas.gas_constant_J_kgK * gas.temperature_K / p.volume_m3;
}

bool compressor_state(const ReservoirParams& p, double pressure_Pa, bool was_on) {
  if (pressure_Pa <= p.cut_in_Pa) return true;
  if (pressure_Pa >= p.cut_out_Pa) return false;
  return was_on;
}

}  // namespace airsusp::physics
