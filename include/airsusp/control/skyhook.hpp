#pragma once
/// Force-tracking skyhook for the air-spring quarter car, limited to what the valve can do
/// (SPEC §7: "other controllers to compare", "command saturation with a controller that
/// still wins").
///
/// The ideal skyhook (Karnopp 1974) puts a damper between the body and an inertial frame:
/// the actuator adds F_sky = −c_sky x2 to the suspension force. The air spring's actuator
/// force is A (P − P0), so the law asks for the reference pressure
///
///   P_ref = clamp(P0 − c_sky x2 / A, P_low, P_high)                                  (1)
///
/// with the reference kept inside the range in which the spring is allowed and the valve
/// can still drive flow:
///
///   P_low  = max(Patm, P_min) + margin,   P_high = min(Ps, P_max) − margin,           (2)
///
/// (P_min, P_max the air spring's datasheet working range, 1–8 bar absolute). It tracks the
/// reference with a first-order pressure loop of bandwidth λ,
///
///   P'_des = −λ (P − P_ref) + Ṗ_ref,   Ṗ_ref = −(c_sky / A) x2'_model,               (3)
///
/// (the reference-rate feed-forward is zero while (1) is clamped; x2'_model = (−Ka ζ − Ca ζ'
/// + A (P − P0)) / Mb, the body acceleration the nominal model predicts without a body force)
/// and turns the rate into a mass flow with the air spring's own equation [3.7] solved for ṁ:
///
///   ṁ_des = (V P'_des + k P A ζ') / (k R T),   V = V0 + A ζ.                          (4)
///
/// The term k P A ζ' / (k R T) in (4) is the feed-forward of the volume change: it makes the
/// valve vent while the spring is compressed (and charge while it extends) at the rate that
/// keeps P where the loop wants it. Without it a closed valve leaves the polytropic
/// stiffness k P0 A² / V0 (34 kN/m at the static point, 1.7 times Ka) in the suspension,
/// and the loop would meet every compression as a pressure error, a travel's worth late.
/// Compensating it is what the skyhook needs: the force it wants is Ka ζ + Ca ζ' from the
/// elastic part and the damper, plus F_sky, and nothing that grows with the compression.
///
/// With a height-dependent spring (ActivePlantParams::spring_table) the same law holds with
/// the table's values at the measured travel: the actuator force is (P − Patm) A(ζ) −
/// (P0 − Patm) A(0), so P_ref = Patm + ((P0 − Patm) A(0) + F_sky) / A(ζ), Ṗ_ref gains the
/// term −(P_ref − Patm) A'(ζ) ζ' / A(ζ), and A ζ' in (4) becomes (dV/dζ) ζ'.
///
/// The command is the valve inversion [4.21] of ṁ_des at the measured pressure, clipped to
/// ±max_command_V. When the path ṁ_des needs has no pressure drop the right way (venting
/// at P ≤ Patm, charging at P ≥ Ps), no opening gives that flow and opening the valve would
/// only move air the wrong way: the command is then 0 V and the decision is reported as
/// saturated (the valve does not deliver the flow the law asked for). `saturated` is set
/// whenever the delivered command differs from the law's: clipped or infeasible.

#include <string>

#include "airsusp/control/controller.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/control/static_pressure.hpp"
#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::control {

/// Tuning of the skyhook law; SI units.
struct SkyhookParams {
  /// c_sky, damping of the body against the inertial frame [N s/m]. Tuned on test 2 (5 cm
  /// bump) at ±5 V and 1 kHz: 3000 gives 3.83 m/s² peak body acceleration, 10000 gives 3.60
  /// (passive 4.07) with 108 % of the passive compression; above about 14000 the valve is
  /// saturated for most of the bump and the peak climbs again (4.38 m/s² at 20000).
  double sky_damping_N_s_m = 10000.0;
  /// λ, bandwidth of the pressure-tracking loop (3) [1/s]; the figures above barely move
  /// between 20 and 100 1/s (the valve's flow, not λ, is the limit), and λ T ≪ 1 at 1 kHz.
  double pressure_loop_1_s = 60.0;
  double max_command_V = 5.0;  ///< the command is clipped to ±this [V]
  /// Margin kept from both ends of the allowed pressure range (2) [Pa].
  double pressure_margin_Pa = 0.5e5;
  /// Feed-forward of the reference rate Ṗ_ref in (3): removes the loop's lag behind P_ref.
  bool reference_rate_feedforward = true;
};

/// The skyhook law's intermediate values at one sample, for logs and tests.
struct SkyhookOutput {
  double sky_force_N = 0.0;                ///< F_sky = −c_sky x2, before the pressure limits
  double reference_pressure_Pa = 0.0;      ///< P_ref (1), absolute
  bool reference_limited = false;          ///< P_ref was clamped to [P_low, P_high]
  double pressure_rate_demand_Pa_s = 0.0;  ///< P'_des (3)
  double mass_flow_demand_kg_s = 0.0;      ///< ṁ_des (4)
  double command_V = 0.0;                  ///< the command to hold, clipped to ±max_command_V
  bool feasible = true;                    ///< false where no command gives ṁ_des
  bool saturated = false;                  ///< clipped or infeasible
};

/// Force-tracking skyhook, clipped to the valve's limits; see the file comment for the law.
/// Memoryless: `reset` has nothing to restore and `step` allocates nothing.
class SkyhookController : public Controller {
 public:
  SkyhookController(const physics::ActivePlantParams& model, const SkyhookParams& params,
                    double levelling_time_s = 10.0);

  std::string name() const override { return "skyhook"; }
  void reset() override { load_.reset(); }
  ControlDecision step(const Measurement& measured, double dt_s) override;
  /// The learned static pressure (static_pressure.hpp).
  int state_size() const override { return 1; }
  void get_state(double* out) const override { out[0] = load_.estimate_Pa(); }
  void set_state(const double* in) override { load_.set_estimate_Pa(in[0]); }
  void state_scales(double* out) const override { out[0] = 1e4; }

  /// The law at one instant for the measured state x; pure.
  SkyhookOutput evaluate(const physics::ActiveState& x) const noexcept;
  /// The same about a static pressure P0' other than the design's [Pa, absolute]: the
  /// reference (1) is P0' + F_sky / A, and the model's body acceleration is that of the
  /// design's car displaced by the same pressure. `step` uses the pressure it learns.
  SkyhookOutput evaluate(const physics::ActiveState& x, double static_pressure_Pa) const noexcept;

  const SkyhookParams& params() const { return params_; }
  const physics::ActivePlantParams& model() const { return model_; }
  double static_pressure_Pa() const { return static_pressure_Pa_; }
  /// P_low and P_high of (2), absolute [Pa].
  double min_reference_pressure_Pa() const { return min_reference_Pa_; }
  double max_reference_pressure_Pa() const { return max_reference_Pa_; }

 private:
  physics::ActivePlantParams model_;
  SkyhookParams params_;
  physics::ActivePlant plant_;  ///< the nominal model: suspension force and volume
  double static_pressure_Pa_;
  double static_force_N_;  ///< (P0 − Patm) A(0), the pressure force that carries Mb g
  double min_reference_Pa_;
  double max_reference_Pa_;
  StaticPressureEstimate load_;
};

/// The registry's entry of `controller.type: skyhook` (controller_registry.hpp): the keys
/// of SkyhookParams in `controller.skyhook`.
ControllerEntry skyhook_entry();

}  // namespace airsusp::control
