#pragma once
/// Sampled linear-quadratic regulator for the air-spring quarter car (SPEC §7).
///
/// Linear model about static equilibrium. State z = (x1, x2, x3, x4, p) with p = P − P0
/// [m, m/s, m, m/s, Pa], input the mass flow ṁ into the spring [kg/s]. The plant is linear
/// in ṁ; near equilibrium the pressure equation [3.7] linearises to
/// P' ≈ (k R T / V0) ṁ − (k P0 A / V0) ζ', the products of V and P with ṁ and ζ' being of
/// second order. The road is a disturbance the model leaves out:
///
///   x1' = x2,   Mb x2' = −Ka ζ − Ca ζ' + A p,   x3' = x4,
///   Mus x4' = Ka ζ + Ca ζ' − Kt x3 − A p,      p' = (k R T / V0) ṁ − (k P0 A / V0) ζ',
///   i.e. z' = Ac z + Bc ṁ,  ζ = x1 − x3, ζ' = x2 − x4.
///
/// With a height-dependent spring (ActivePlantParams::spring_table) the linearisation takes
/// the table at ζ = 0: A → A(0), V0 → V(0), A ζ' in p' → V'(0) ζ', and the body force gains
/// the stiffness term (P0 − Patm) A'(0) ζ. Bump stops are not engaged at the static height.
///
/// Performance output y = Cy z + Dy ṁ = (body acceleration x2', travel ζ, tyre deflection x3
/// (the road is unknown, so x3 stands for x3 − r), body velocity x2); Dy = 0 because the
/// body acceleration depends on p, not on ṁ. With W = diag(w_acc, w_travel, w_tyre, w_vel)
/// the continuous cost
///
///   J = ∫ (yᵀ W y + w_flow ṁ²) dt = ∫ (zᵀ Qc z + 2 zᵀ Nc ṁ + Rc ṁ²) dt,
///   Qc = Cyᵀ W Cy,  Nc = Cyᵀ W Dy,  Rc = w_flow + Dyᵀ W Dy,
///
/// couples the states through the acceleration row of Cy. The ECU holds ṁ over each sample
/// period T (zero-order hold). Discretising the model *and* the cost exactly over one period
/// (Van Loan 1978) uses one matrix exponential of the augmented matrix:
///
///   Ā = [Ac Bc; 0 0],   Q̄ = [Qc Nc; Ncᵀ Rc],   exp([−Āᵀ Q̄; 0 Ā] T) = [F11 F12; 0 F22],
///   F22 = e^{Ā T} = [Ad Bd; 0 1],   [Qd Nd; Ndᵀ Rd] = F22ᵀ F12 = ∫₀ᵀ e^{Āᵀ s} Q̄ e^{Ā s} ds.
///
/// The sampled cost has a cross term Nd ≠ 0 even though Nc = 0 (the state moves while ṁ is
/// held). The discrete algebraic Riccati equation with cross term
///
///   P = Adᵀ P Ad − (Adᵀ P Bd + Nd)(Rd + Bdᵀ P Bd)⁻¹(Bdᵀ P Ad + Ndᵀ) + Qd
///
/// is solved by the structure-preserving doubling algorithm (Chu, Fan, Lin 2005) after
/// removing the cross term (Â = Ad − Bd Rd⁻¹ Ndᵀ, Q̂ = Qd − Nd Rd⁻¹ Ndᵀ, G = Bd Rd⁻¹ Bdᵀ):
///
///   A_{k+1} = A_k (I + G_k H_k)⁻¹ A_k,   G_{k+1} = G_k + A_k (I + G_k H_k)⁻¹ G_k A_kᵀ,
///   H_{k+1} = H_k + A_kᵀ H_k (I + G_k H_k)⁻¹ A_k,   A_0 = Â, G_0 = G, H_0 = Q̂,
///
/// H_k → P quadratically (the k-th iterate equals 2^k steps of the Riccati difference
/// equation). All of it runs in state coordinates scaled to O(1) (1 cm, 0.1 m/s, 1 cm, 1 m/s,
/// 0.1 bar; 1 g/s) and is mapped back. The law is ṁ = −K z with
/// K = (Rd + Bdᵀ P Bd)⁻¹ (Bdᵀ P Ad + Ndᵀ); the command is the valve inversion [4.21] of ṁ at
/// the measured pressure, clipped to ±max_command_V (an infeasible inversion gives 0 V,
/// reported as saturated, as in the skyhook law).
///
/// The actuator the law drives is part of the design (docs/controllers.md, "LQR"):
///  - the spool: where the design model has one, its lag between the commanded flow ṁ_c and
///    the flow q the valve lets through is two more states, q̈ = ωn² (ṁ_c − q) − 2 ζ ωn q̇,
///    and p' takes (k R T / V0) q; the controller runs the spool model itself (it is driven by
///    its own commands), so the gain acts on the whole state;
///  - the hold: the sampled model and cost above are exact for ṁ_c held over T;
///  - the measurement delay D of the design: the gain is the undelayed one, applied to the
///    state predicted D samples ahead through Ad, Bd with the flows commanded since (for a
///    known delay the optimal law of the delayed system);
///  - the load: p = P − P̂0 with the static pressure learned by levelling on the measured
///    travel (static_pressure.hpp), so a heavier car than designed is a new rest, not a
///    pressure error.

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <string>

#include "airsusp/control/controller.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/control/design_model.hpp"
#include "airsusp/control/static_pressure.hpp"
#include "airsusp/physics/quarter_car.hpp"

namespace airsusp::control {

/// Weights of the performance output and of the input in J; each per the square of its unit.
///
/// The travel weight must be > 0: the model has an eigenvalue 0, the ride-height mode (more
/// air, body higher, at rest), that neither the acceleration nor the tyre deflection sees;
/// without it the Riccati equation has no stabilising solution. Defaults and how they were
/// chosen: docs/controllers.md, "LQR".
struct LqrWeights {
  double body_accel = 1.0;         ///< per (m/s²)²
  double travel = 1.0e4;           ///< per m² of ζ
  double tyre_deflection = 1.0e3;  ///< per m² of x3 (x3 − r with the road unknown)
  double body_velocity = 0.0;      ///< per (m/s)² of x2
  double mass_flow = 30.0;         ///< per (kg/s)² of the commanded flow ṁ_c (the input)
  /// per (kg/s²)² of the rate of the flow the spool lets through, q̇ (with a spool model
  /// only): a penalty on the loop's bandwidth that keeps it below the spool's.
  double flow_rate = 0.0;
};

/// The LQR's parameters in a scenario (`controller.lqr`): the weights of its cost and the
/// limit of its command.
struct LqrParams {
  LqrWeights weights;
  double max_command_V = 5.0;  ///< the command is clipped to ±this [V]
};

using LqrStateMatrix = Eigen::Matrix<double, 5, 5>;
using LqrInputMatrix = Eigen::Matrix<double, 5, 1>;
using LqrGain = Eigen::Matrix<double, 1, 5>;

/// The continuous model, its sampled equivalent, the Riccati solution and the gain. With a
/// spool the state is (z, q, q̇): q [kg/s] the flow the spool lets through, following the
/// commanded flow ṁ_c through the spool's lag q̈ = ωn² (ṁ_c − q) − 2 ζ ωn q̇, and p' takes
/// (k R T / V0) q instead of ṁ. Matrices are sized to the state (5 or 7).
struct LqrDesign {
  double sample_period_s = 0.0;              ///< T
  int spool_states = 0;                      ///< 0, or 2 with the design's spool
  int delay_samples = 0;                     ///< D: the measurement delay the predictor removes
  Eigen::MatrixXd a_c;                       ///< Ac
  Eigen::VectorXd b_c;                       ///< Bc [state units per (kg/s) per s]
  Eigen::MatrixXd c_y;                       ///< Cy, rows (x2', ζ, x3, x2)
  Eigen::MatrixXd q_c;                       ///< Qc = Cyᵀ W Cy (+ w_rate on q̇)
  Eigen::VectorXd n_c;                       ///< Nc = Cyᵀ W Dy (zero: Dy = 0)
  double r_c = 0.0;                          ///< Rc
  Eigen::MatrixXd a_d;                       ///< Ad = e^{Ac T}
  Eigen::VectorXd b_d;                       ///< Bd = ∫₀ᵀ e^{Ac s} ds Bc
  Eigen::MatrixXd q_d;                       ///< Qd, the sampled state weight
  Eigen::VectorXd n_d;                       ///< Nd, the sampled cross weight
  double r_d = 0.0;                          ///< Rd, the sampled input weight
  Eigen::MatrixXd p;                         ///< the stabilising solution of the DARE
  Eigen::RowVectorXd k;                      ///< ṁ_c = −K x̂
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< of Ad − Bd K
  int doubling_iterations = 0;               ///< SDA iterations to convergence
};

/// The linear model (Ac, Bc) and the output matrix Cy of the file comment for the plant.
void linear_model(const physics::ActivePlantParams& model, LqrStateMatrix& a_c, LqrInputMatrix& b_c,
                  Eigen::Matrix<double, 4, 5>& c_y);

/// Designs the sampled LQR for a design model: its car, its spool (when it has one, the
/// state gains the spool's flow q and its rate), its ECU rate (ZOH) and its measurement
/// delay (removed by the controller's predictor, so the gain is the undelayed one). Throws
/// std::invalid_argument for negative weights, a non-positive flow weight or rate, and
/// std::runtime_error when the doubling algorithm does not converge (the weights leave a
/// mode undetectable).
LqrDesign design_lqr(const DesignModel& design, const LqrWeights& weights);

/// The design for the plant `model` without spool or delay at `sample_rate_Hz`.
LqrDesign design_lqr(const physics::ActivePlantParams& model, const LqrWeights& weights,
                     double sample_rate_Hz);

/// Residual of the DARE with cross term at X:
/// Adᵀ X Ad − X − (Adᵀ X Bd + Nd)(Rd + Bdᵀ X Bd)⁻¹(Bdᵀ X Ad + Ndᵀ) + Qd.
Eigen::MatrixXd dare_residual(const LqrDesign& design, const Eigen::MatrixXd& x);

/// The LQR as an ECU runs it. At each sample, with the measurement y_{k−D} (D samples late):
///  1. z = (x1, x2, x3, x4, P − P̂0) with P̂0 the learned static pressure
///     (static_pressure.hpp), not the design's;
///  2. the state D samples ago, (z, q, q̇) with the spool model's state of then, is predicted
///     to now through the sampled model with the flows commanded since: x̂_k;
///  3. ṁ_c = −K x̂_k, inverted at the measured pressure into u and clipped to ±max_command_V
///     (an infeasible inversion gives 0 V, reported as saturated);
///  4. the spool model and the memory of past flows advance with the flow the clipped
///     command gives, ṁ_c · u_clipped / u (0 where infeasible).
/// The gain is designed once, in the constructor; `step` allocates nothing.
class LqrController : public Controller {
 public:
  /// `levelling_time_s`: τ of the learned static pressure (static_pressure.hpp) [s], > 0
  /// (inf: hold the first measurement).
  LqrController(const DesignModel& design, const LqrWeights& weights, double max_command_V = 5.0,
                double levelling_time_s = 10.0);
  /// Without spool or delay in the design, at `sample_rate_Hz`.
  LqrController(const physics::ActivePlantParams& model, const LqrWeights& weights,
                double sample_rate_Hz, double max_command_V = 5.0, double levelling_time_s = 10.0);

  std::string name() const override { return "lqr"; }
  void reset() override;
  ControlDecision step(const Measurement& measured, double dt_s) override;
  int state_size() const override;
  void get_state(double* out) const override;
  void set_state(const double* in) override;
  void state_scales(double* out) const override;

  /// The gain on the measured part z (the first five entries of K).
  LqrGain gain() const { return design_.k.head<5>(); }
  const LqrDesign& design() const { return design_; }
  /// The design model's static pressure [Pa].
  double static_pressure_Pa() const { return static_pressure_Pa_; }
  const StaticPressureEstimate& static_pressure_estimate() const { return load_; }

 private:
  physics::ActivePlantParams model_;
  LqrDesign design_;
  double max_command_V_;
  double static_pressure_Pa_;
  StaticPressureEstimate load_;
  // The spool model's state D samples ago (q, q̇), and the flows commanded since, oldest
  // first (a ring of D entries).
  double spool_flow_ = 0.0;
  double spool_flow_rate_ = 0.0;
  std::array<double, kMaxDesignDelaySamples> past_flows_{};
  int ring_head_ = 0;
  // Workspace of the prediction, sized once.
  Eigen::VectorXd predicted_;
  Eigen::VectorXd scratch_;
};

/// The registry's entry of `controller.type: lqr` (controller_registry.hpp): the keys of
/// LqrParams in `controller.lqr`.
ControllerEntry lqr_entry();

}  // namespace airsusp::control
