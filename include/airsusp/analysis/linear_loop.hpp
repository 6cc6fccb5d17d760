#pragma once
/// The sampled closed loop linearised about static equilibrium: the plant (quarter car, air
/// spring, valve and, when modelled, the spool) in continuous time, held by the ECU's
/// zero-order hold, the measurement delay, and the controller as the discrete-time system it
/// is at rest (docs/controllers.md, "Margins").
///
/// Plant. x' = A x + B u with x = (x1, x2, x3, x4, P[, s, s']) about the plant's own static
/// point (P0 of its body mass), u the ECU's command [V]: ActivePlant::jacobian, the spool's
/// lag s'' = ωn² (u − s) − 2 ζ ωn s' and ∂P'/∂s = (k R T / V0) ∂ṁ/∂s. The valve's flow is
/// linear in the opening on each side of zero but with two slopes, G_c = ∂ṁ/∂u charging from
/// the supply and G_v venting to the atmosphere (choked at P0: Ps C0 φ* Amax/umax and
/// P0 C0 φ* Amax/umax, a factor Ps/P0 ≈ 2 apart): the loop is linearised once per side. The
/// measured output is y = (x1, x2, x3, x4, P). Held over T = 1/f_ECU:
///   exp([A B; 0 0] T) = [Ad Bd; 0 1],   x_{k+1} = Ad x_k + Bd u_k.
/// A dead band of the valve drive is taken as its slope beyond it (1), the saturation as its
/// slope inside (1); the supply pressure is held (a reservoir's at its initial pressure).
///
/// Controller. From y_{k−d} (d samples late) to the flow it commands,
///   ξ_{k+1} = Ac ξ_k + Bc y_{k−d},   ṁ_k = Cc ξ_k + Dc y_{k−d},   u_k = ṁ_k / G̃,
/// by central differences of Controller::step about its rest (the state it keeps at the
/// static measurement) and its own inversion slope 1/G̃ on the side, measured from a small
/// flow of that sign. The inversion of the design's valve and the plant's valve cancel on
/// each side when the design is the plant (G̃ = G): the sides then give the same loop.
///
/// Loop broken at the valve command. With an input v at the plant's command and the
/// controller's command u_c as output, the open loop (state x, the delay line y_{k−1..k−d},
/// ξ) is z_{k+1} = F z_k + g v_k, u_c = h z_k, and L(z) = −h (zI − F)⁻¹ g is the loop
/// transfer function in the negative-feedback convention: closed, u = u_c, i.e.
/// z_{k+1} = (F + g h) z_k.
///
/// Road input. The tyre's dynamic load Kt (r − x3) makes the road height r [m] a second,
/// continuous input of the plant, x' = A x + B u + E r with E = (0, 0, 0, Kt/Mus[, 0, 0])
/// (no tyre damping in the model; the tyre in contact at the static point). For
/// r(t) = e^{jωt} the loop's steady state at the fundamental (road_response) is, with
/// z = e^{jωT} and s = jω: the road's own part X_r = (sI − A)⁻¹ E, seen by the law as
/// W = X_r measured at the samples; the law's K(z) = (Cc (zI − Ac)⁻¹ Bc + Dc) / G̃ and the
/// held plant P(z) = (zI − Ad)⁻¹ Bd (measured rows) close into the command samples
///   u_k = U z^k,   U = K z^{−d} W / (1 − K z^{−d} P),
/// and the plant's state carries at ω the held command's fundamental, U (1 − z⁻¹)/(sT):
///   X = X_r + (sI − A)⁻¹ B U (1 − z⁻¹)/(sT).
/// The held command's other components (ω + 2πk/T) are the images of the sampling; they
/// are not in X.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "airsusp/sim/simulation.hpp"

namespace airsusp::analysis {

/// Which slope of the valve's flow the linearisation takes.
enum class ValveSide { kCharging, kVenting };
const char* to_string(ValveSide side);

/// A linearised sampled loop, its blocks and the loop broken at the valve command.
struct LinearLoop {
  ValveSide side = ValveSide::kCharging;
  double sample_period_s = 1.0e-3;           ///< T, the ECU period
  int delay_samples = 0;                     ///< d, the plant's measurement delay
  std::vector<std::string> plant_states;     ///< names with units, e.g. "x1_m"
  Eigen::MatrixXd plant_a;                   ///< A (continuous)
  Eigen::VectorXd plant_b;                   ///< B [per V]
  Eigen::MatrixXd plant_ad;                  ///< Ad = e^{A T}
  Eigen::VectorXd plant_bd;                  ///< Bd = ∫₀ᵀ e^{A s} ds B
  Eigen::VectorXd plant_road;                ///< E = ∂x'/∂r [per s² or per s] (continuous)
  double plant_flow_gain_kg_sV = 0.0;        ///< G: ∂ṁ/∂u of the plant's valve on this side
  int controller_states = 0;                 ///< m
  Eigen::MatrixXd controller_a;              ///< Ac (m × m)
  Eigen::MatrixXd controller_b;              ///< Bc (m × 5)
  Eigen::RowVectorXd controller_c;           ///< Cc [kg/s per state unit]
  Eigen::RowVectorXd controller_d;           ///< Dc [kg/s per measured unit]
  double controller_inversion_V_kg_s = 0.0;  ///< 1/G̃: the law's volts per kg/s on this side
  Eigen::MatrixXd open_a;                    ///< F
  Eigen::VectorXd open_b;                    ///< g
  Eigen::RowVectorXd open_c;                 ///< h
  Eigen::MatrixXd closed_a;                  ///< F + g h
};

/// A set-up that cannot be linearised (not sampled, no active system, a controller that is
/// not at rest at the static point); what() says why.
class LinearisationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Linearises the sampled loop of `setup` (ecu.sampled; its controller built from its design
/// model) about the plant's static point, on one side of the valve. Throws LinearisationError.
LinearLoop linearise_loop(const sim::RunSetup& setup, ValveSide side);

/// L(e^{jωT}) at ω = 2π f.
std::complex<double> loop_response(const LinearLoop& loop, double frequency_Hz);

/// The closed loop's steady response to a road r(t) = e^{jωt} [m] at ω = 2π f (see
/// "Road input" above), per metre of road.
struct LoopRoadResponse {
  Eigen::VectorXcd plant_state;  ///< X: the fundamental of each plant state [state unit/m]
  std::complex<double> command_V_m = 0.0;  ///< U: the command samples [V/m]
};
LoopRoadResponse road_response(const LinearLoop& loop, double frequency_Hz);

}  // namespace airsusp::analysis
