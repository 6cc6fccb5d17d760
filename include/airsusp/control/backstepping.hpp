#pragma once
/// Road-adaptive nonlinear backstepping law of the thesis (chapter 4; SPEC §2), with the
/// valve inversion [4.21]. A self-contained object: it allocates nothing after construction
/// and can be called by an embedded target without the simulator.

#include "airsusp/control/comfort_band.hpp"
#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::control {

/// Gains of the law (Table B.1), in SI.
struct BacksteppingGains {
  double c1_1_s = 500.0;  ///< c1 [1/s]
  double c2_1_s = 500.0;  ///< c2 [1/s]
  double c3_1_s = 500.0;  ///< c3 [1/s]
  /// b3 [m² s / Pa²], weight of the road-robustness term b3 h3² e3. Table B.1's 0.01 is
  /// for pressure in bar; in Pa it is 0.01 · (1e-5)² = 1e-12 (SPEC §2).
  double b3 = 1.0e-12;
  double epsilon0_1_s = 1.5;   ///< ε0, filter rate inside the comfort band [1/s]
  double kappa1_1_s = 0.0125;  ///< κ1, gain of φ_m on the filter rate [1/s]
};

/// Everything the law computes at one instant.
struct BacksteppingOutput {
  double command_V = 0.0;                  ///< valve command u [V], not saturated
  bool feasible = true;                    ///< false where no valve command can give the flow
  double filter_rate_m_s = 0.0;            ///< x̄3' = −ρ (x̄3 − x3) [4.2]
  double mass_flow_demand_kg_s = 0.0;      ///< ṁ_des [4.21]
  double pressure_rate_demand_Pa_s = 0.0;  ///< P'_des [4.20]
  double e1_m = 0.0;                       ///< e1 = x1 − x̄3 [4.10]
  double e2_m_s = 0.0;                     ///< e2 = x2 − α1 [4.12]
  double e3_Pa = 0.0;                      ///< e3 = (P − P0) − α2 [4.15]
  double alpha1_m_s = 0.0;                 ///< α1 [4.13]
  double alpha1_rate_m_s2 = 0.0;           ///< α̇1
  double alpha2_Pa = 0.0;                  ///< α2 [4.15], gauge pressure relative to P0
  double alpha2_rate_Pa_s = 0.0;           ///< α̇2 with r = 0
  double h3 = 0.0;       ///< h3 = (∂α2/∂x4) Kt/Mus [Pa/(m s)], α̇2 = α̇2|r=0 + h3 r
  double rho_1_s = 0.0;  ///< ρ = ε0 + κ1 φ_m(ζ) [4.4]
};

/// The backstepping law for the air-spring quarter car, model-based on nominal plant
/// parameters. Full-state feedback; the road r and any body force are unknown to it.
class BacksteppingController {
 public:
  BacksteppingController(const physics::ActivePlantParams& model, const BacksteppingGains& gains);

  const BacksteppingGains& gains() const { return gains_; }
  const physics::ActivePlantParams& model() const { return model_; }

  /// The law at one instant for the measured plant state x, filter state x̄3 [m] and the
  /// comfort band in force. Pure: the same arguments always give the same output.
  BacksteppingOutput evaluate(const physics::ActiveState& x, double filter_m,
                              const ComfortBand& band) const noexcept;
  /// The same with the valve inverted at `supply_pressure_Pa` [Pa, absolute] (a finite
  /// reservoir's, passed by the loop that measures it); NaN: at the model's Ps.
  BacksteppingOutput evaluate(const physics::ActiveState& x, double filter_m,
                              const ComfortBand& band, double supply_pressure_Pa) const noexcept;

  /// For a target that calls the law every `dt_s` seconds: evaluates it with the filter
  /// state it holds, then advances the filter exactly over dt with ρ and x3 held.
  BacksteppingOutput step(const physics::ActiveState& x, double dt_s,
                          const ComfortBand& band) noexcept;

  void reset(double filter_m = 0.0) noexcept { filter_m_ = filter_m; }

  /// The supply pressure the valve inversion works with from now on [Pa, absolute] (a
  /// finite reservoir's, measured); the model's Ps until called.
  void set_supply_pressure_Pa(double pressure_Pa) noexcept {
    model_.valve.supply_pressure_Pa = pressure_Pa;
  }
  double filter_m() const noexcept { return filter_m_; }

 private:
  BacksteppingOutput evaluate_with(const physics::ValveParams& valve,
                                   const physics::ActiveState& x, double filter_m,
                                   const ComfortBand& band) const noexcept;

  physics::ActivePlantParams model_;
  BacksteppingGains gains_;
  double static_pressure_Pa_;
  double filter_m_ = 0.0;
};

}  // namespace airsusp::control
