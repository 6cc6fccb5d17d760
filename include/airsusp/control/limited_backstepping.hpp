#pragma once
/// Command-limited backstepping for the air-spring quarter car (docs/controllers.md,
/// "Command-limited backstepping"): the comfort objective of the thesis (chapter 4; SPEC §2)
/// redesigned for a real valve, |u| ≤ umax = 5 V, sampled with a zero-order hold.
///
/// Differences from the thesis law (backstepping.hpp):
///  - the third error is a force, e3 = A (P − P0) − F^c [N], not a pressure [Pa];
///  - the virtual control α2 (a desired force) is limited to a pressure band and passed
///    through a critically damped command filter that supplies F^c and Ḟ^c, so α̇2, which
///    needs the unknown road (the thesis' h3 r), is never computed;
///  - the last step plans a force rate w [N/s], which the valve delivers within the limits
///    its flow allows; the gaps the command filter and the valve limit leave are carried by
///    three compensation states ξ (command-filtered backstepping, Farrell, Polycarpou, Sharma
///    and Dong, IEEE TAC 54(6), 2009), so that the compensated errors v = e − ξ obey
///      v̇1 = −(c1 + ρ) v1 + v2,  v̇2 = −λ1 v1 − c2 v2 + v3/Mb,  v̇3 = −λ3 Mb v2 − c3 v3,
///    for any road and whatever the valve limit does; V = ½(λ1 v1² + v2² + v3²/(λ3 Mb²))
///    decays at the rate 2 min(c1 + ε0, c2, c3);
///  - gains fit the valve (tens of 1/s, not 500).

#include <string>

#include "airsusp/control/comfort_band.hpp"
#include "airsusp/control/controller.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/control/road_adaptation.hpp"
#include "airsusp/control/static_pressure.hpp"
#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::control {

/// Design parameters, SI. Defaults and how they were chosen: docs/controllers.md, "Tuning".
/// The (v1, v2) loop s² + (c1 + ε0 + c2) s + (c1 + ε0) c2 + λ1 = s² + 6.5 s + 35 has
/// ω = 5.9 rad/s (0.94 Hz, below the passive body mode of 1.3 Hz) and damping 0.55; the force
/// loop c3 = 12 1/s asks c3 |e3| ≈ 12 kN/s for a 1 kN force error, half the valve's venting
/// capacity at rest (27 kN/s; 56 kN/s charging); the command filter (48 Hz) lies above the
/// wheel hop (9 Hz) and well below the 1 kHz sampling. The comfort band and its road
/// adaptation are those of the thesis (RoadAdaptationParams), with a smooth band of our own.
struct LimitedBacksteppingParams {
  double c1_1_s = 2.5;   ///< c1 [1/s], rate of the body-position error e1
  double c2_1_s = 2.5;   ///< c2 [1/s], rate of the body-velocity error e2
  double c3_1_s = 12.0;  ///< c3 [1/s], rate of the force error e3
  /// λ1 [1/s²]: weight of v1² in V, and the position feedback −Mb λ1 v1 in α2.
  double lambda1_1_s2 = 25.0;
  /// λ3 [1/s²]: V weighs (v3/Mb)² by 1/λ3; the velocity feedback −λ3 Mb v2 in w_des.
  double lambda3_1_s2 = 25.0;
  double epsilon0_1_s = 1.5;  ///< ε0 [1/s], filter rate inside the comfort band [4.4] (thesis)
  double kappa1_1_s = 1.5;    ///< κ1 [1/s], gain of φ_m on the filter rate [4.4]
  /// Comfort band and its road adaptation (Figure 4.3): smooth band (m1, m2) =
  /// (0.030, 0.050) m, rough band as the thesis preset, t_SR = m1 + m2 = 0.080 m, t_RS and
  /// T_dwell as the thesis preset.
  RoadAdaptationParams road{
      .enabled = true,
      .smooth = ComfortBand{0.030, 0.050},
      .rough = ComfortBand{0.005, 0.055},
      .smooth_to_rough_travel_m = 0.080,
      .rough_to_smooth_travel_m = 0.01,
      .dwell_s = 1.0,
  };
  /// ω_f [rad/s]: natural frequency of the critically damped command filter of α2.
  double filter_natural_frequency_rad_s = 150.0;
  /// The desired force is kept to A (P_lo − P0) ≤ F^c ≤ A (P_hi − P0): a band inside the air
  /// spring's 1–8 bar working range, absolute pressures [Pa].
  double min_desired_pressure_Pa = 1.6e5;
  double max_desired_pressure_Pa = 7.0e5;
  double max_command_V = 5.0;  ///< |u| ≤ umax [V]
  /// Floor of the volume the law divides by, as a fraction of V0, so that the law stays
  /// finite for any measured travel (the plant itself is not physical below it).
  double min_volume_fraction = 0.01;
};

/// The law's own state: the wheel filter, the command filter of α2 and the compensation of
/// the filter's and the valve's gaps.
struct LimitedBacksteppingState {
  double filter_m = 0.0;                ///< x̄3 [m], x̄3' = −ρ (x̄3 − x3) [4.2]
  double force_command_N = 0.0;         ///< F^c [N], the filtered, limited desired force
  double force_command_rate_N_s = 0.0;  ///< Ḟ^c [N/s]
  double xi1_m = 0.0;                   ///< ξ1 [m]
  double xi2_m_s = 0.0;                 ///< ξ2 [m/s]
  double xi3_N = 0.0;                   ///< ξ3 [N]
};

/// The largest force rates the valve can give at a state [N/s], from w = (k R T A / V) ṁ with
/// |u| = umax: charging from the supply (0 when P ≥ Ps) and venting to the atmosphere (0
/// when P ≤ Patm), both ≥ 0.
struct ValveForceRateCapacity {
  double charging_N_s = 0.0;
  double venting_N_s = 0.0;
};

/// Everything the law computes at one instant.
struct LimitedBacksteppingOutput {
  double command_V = 0.0;            ///< u, within ±max_command_V
  double unlimited_command_V = 0.0;  ///< the command the flow demand needs (±inf: infeasible)
  bool saturated = false;            ///< |unlimited u| > umax, or no flow the wanted way
  double travel_m = 0.0;             ///< ζ = x1 − x3
  double travel_rate_m_s = 0.0;      ///< ζ' = x2 − x4
  double rho_1_s = 0.0;              ///< ρ = ε0 + κ1 φ_m(ζ) [4.4]
  double rho_travel_1_ms = 0.0;      ///< ρ_ζ = dρ/dζ = κ1 φ_m'(ζ) [1/(m s)]
  double e1_m = 0.0;                 ///< e1 = x1 − x̄3
  double e1_rate_m_s = 0.0;          ///< ė1 = x2 + ρ (ζ − e1)
  double alpha1_m_s = 0.0;           ///< α1 = −c1 e1 − ρ ζ
  double alpha1_rate_m_s2 = 0.0;     ///< α̇1 = −c1 ė1 − (ρ_ζ ζ + ρ) ζ'
  double e2_m_s = 0.0;               ///< e2 = x2 − α1
  /// α2 = Ka ζ + Ca ζ' + Mb (α̇1 − c2 e2 − λ1 v1), the desired force [N]
  double alpha2_N = 0.0;
  double limited_alpha2_N = 0.0;  ///< α2 limited to the pressure band, the filter's input
  double force_N = 0.0;           ///< F = A (P − P0)
  double e3_N = 0.0;              ///< e3 = F − F^c
  double v1_m = 0.0;              ///< v1 = e1 − ξ1
  double v2_m_s = 0.0;            ///< v2 = e2 − ξ2
  double v3_N = 0.0;              ///< v3 = e3 − ξ3
  double compression_force_rate_N_s = 0.0;  ///< w_c = k P A² ζ' / V; F' = w − w_c
  double force_rate_demand_N_s = 0.0;       ///< w_des = w_c + Ḟ^c − c3 e3 − λ3 Mb v2
  double valve_force_rate_N_s = 0.0;        ///< w = (k R T A / V) ṁ(u, P) the held u gives now
  double mass_flow_demand_kg_s = 0.0;       ///< ṁ_des = V w_des / (k R T A)
  double mass_flow_kg_s = 0.0;              ///< ṁ(u, P)
  ValveForceRateCapacity capacity;          ///< what the valve can give here
  double lyapunov_m2_s2 = 0.0;              ///< V = ½(λ1 v1² + v2² + v3²/(λ3 Mb²))
  /// The V̇ the design guarantees without body force: −λ1 (c1+ρ) v1² − c2 v2² − c3 v3²/(λ3 Mb²).
  double lyapunov_rate_m2_s3 = 0.0;
  LimitedBacksteppingState state_rate;  ///< time derivative of the law's state
};

/// The command-limited backstepping law, model-based on the nominal plant. Full-state
/// feedback; the road r and any body force are unknown to it.
class LimitedBacksteppingController final : public Controller {
 public:
  /// Throws std::invalid_argument for non-positive gains, rates or limits, a pressure band
  /// outside (Patm, Ps), a sample rate that is not finite and positive, naming the field.
  LimitedBacksteppingController(const physics::ActivePlantParams& model,
                                const LimitedBacksteppingParams& params, double sample_rate_Hz,
                                double levelling_time_s = 10.0);

  std::string name() const override { return "limited_backstepping"; }
  void reset() override;
  /// One sample: updates the road adaptation with ζ, evaluates the law with the state it
  /// holds, and advances that state over dt_s with the measurement and command held
  /// (filters exactly, the compensation by exponential integration).
  ControlDecision step(const Measurement& measured, double dt_s) override;
  /// The state (LimitedBacksteppingState in its order) and the learned static pressure.
  int state_size() const override { return 7; }
  void get_state(double* out) const override;
  void set_state(const double* in) override;
  void state_scales(double* out) const override;

  /// The law at one instant for the measured plant state x and the law's state s, in the
  /// comfort band `band`. Pure. Its `state_rate` is the continuous-time right-hand side of
  /// the law's state with the valve command the output holds: with it, the plant and the law
  /// form one ODE along which V̇ = lyapunov_rate exactly (tests/control).
  LimitedBacksteppingOutput evaluate(const physics::ActiveState& x,
                                     const LimitedBacksteppingState& s,
                                     const ComfortBand& band) const noexcept;
  /// The same about a static pressure P0' other than the design's [Pa, absolute]: the force
  /// F = A (P − P0') and its band A (P_lo − P0') … A (P_hi − P0') (widened to hold 0). `step`
  /// uses the static pressure it learns (static_pressure.hpp).
  LimitedBacksteppingOutput evaluate(const physics::ActiveState& x,
                                     const LimitedBacksteppingState& s, const ComfortBand& band,
                                     double static_pressure_Pa) const noexcept;

  /// Force-rate capacity of the valve at travel ζ [m] and absolute pressure P [Pa].
  ValveForceRateCapacity capacity(double travel_m, double pressure_Pa) const noexcept;

  const LimitedBacksteppingParams& params() const noexcept { return params_; }
  const physics::ActivePlantParams& model() const noexcept { return model_; }
  const LimitedBacksteppingState& state() const noexcept { return state_; }
  const RoadAdaptation& road_adaptation() const noexcept { return road_; }
  double sample_rate_Hz() const noexcept { return sample_rate_Hz_; }
  /// The output of the last `step`.
  const LimitedBacksteppingOutput& last_output() const noexcept { return last_; }
  /// The guaranteed decay rate of V, 2 min(c1 + ε0, c2, c3) [1/s].
  double lyapunov_decay_rate_1_s() const noexcept;

 private:
  physics::ActivePlantParams model_;
  LimitedBacksteppingParams params_;
  double sample_rate_Hz_;
  double static_pressure_Pa_;
  double gas_factor_;  ///< k R T [J/kg]
  StaticPressureEstimate load_;
  RoadAdaptation road_;
  LimitedBacksteppingState state_{};
  LimitedBacksteppingOutput last_{};
};

/// The registry's entry of `controller.type: limited_backstepping` (controller_registry.hpp):
/// the keys of LimitedBacksteppingParams in `controller.limited_backstepping`.
ControllerEntry limited_backstepping_entry();

}  // namespace airsusp::control
