#include "airsusp/control/lqr.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "airsusp/control/valve_inversion.hpp"

namespace airsusp::control {

using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;

namespace {

constexpr int kStates = 5;
constexpr int kAugmented = kStates + 1;  // the state and the held input
using Augmented = Eigen::Matrix<double, kAugmented, kAugmented>;
using VanLoan = Eigen::Matrix<double, 2 * kAugmented, 2 * kAugmented>;

/// Scales of the state and the input that make the design's matrices O(1): 1 cm, 0.1 m/s,
/// 1 cm, 0.1 m/s, 0.1 bar; 1 g/s. z = S z̃, ṁ = s_u ũ.
const Eigen::Matrix<double, kStates, 1> kStateScale =
    (Eigen::Matrix<double, kStates, 1>() << 1.0e-2, 1.0e-1, 1.0e-2, 1.0e-1, 1.0e4).finished();
constexpr double kInputScale = 1.0e-3;

constexpr int kMaxDoublingIterations = 60;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("LQR design: " + what);
}

void require_weight(double value, const char* key) {
  require(
      std::isfinite(value) && value >= 0.0,
      std::string("weight ") + key + " = " + std::to_string(value) + " must be finite and >= 0");
}

/// The stabilising solution of P = Âᵀ P (I + G P)⁻¹ Â + Q̂ by the structure-preserving
/// doubling algorithm; `iterations` receives the number of doubling steps.
LqrStateMatrix solve_dare_doubling(const LqrStateMatrix& a_hat, const LqrStateMatrix& g,
                                   const LqrStateMatrix& q_hat, int& iterations) {
  const LqrStateMatrix identity = LqrStateMatrix::Identity();
  LqrStateMatrix a = a_hat;
  LqrStateMatrix gk = g;
  LqrStateMatrix h = q_hat;
  for (iterations = 1; iterations <= kMaxDoublingIterations; ++iterations) {
    const Eigen::PartialPivLU<LqrStateMatrix> w(identity + gk * h);
    const LqrStateMatrix w_a = w.solve(a);   // (I + G H)⁻¹ A
    const LqrStateMatrix w_g = w.solve(gk);  // (I + G H)⁻¹ G
    const LqrStateMatrix h_next = h + a.transpose() * h * w_a;
    gk = gk + a * w_g * a.transpose();
    a = a * w_a;
    // Keep the iterates symmetric against rounding.
    gk = 0.5 * (gk + gk.transpose()).eval();
    const LqrStateMatrix h_sym = 0.5 * (h_next + h_next.transpose());
    const double change = (h_sym - h).norm();
    h = h_sym;
    if (!h.allFinite()) break;
    if (change <= 1.0e-13 * h.norm()) return h;
  }
  throw std::runtime_error(
      "LQR design: the doubling algorithm for the Riccati equation did not converge in " +
      std::to_string(kMaxDoublingIterations) +
      " iterations; the weights must observe every unstable or marginal mode (a travel weight "
      "> 0 observes the ride-height mode)");
}

}  // namespace

void linear_model(const physics::ActivePlantParams& model, LqrStateMatrix& a_c, LqrInputMatrix& b_c,
                  Eigen::Matrix<double, 4, 5>& c_y) {
  const double mb = model.car.sprung_mass_kg;
  const double mus = model.car.unsprung_mass_kg;
  const double ka = model.spring.stiffness_N_m;
  const double ca = model.car.damping_N_s_m;
  const double kt = model.car.tyre_stiffness_N_m;
  const double k = model.gas.polytropic_exponent;
  const double p0 = physics::static_pressure_Pa(model);
  const double rt = model.gas.gas_constant_J_kgK * model.gas.temperature_K;
  // The spring at the static height: A(0), V(0), dV/dζ(0) and the stiffness of the area's
  // slope (P0 − Patm) dA/dζ(0) (A, V0, A and 0 for the thesis' constant-area spring).
  const physics::TabulatedAirSpring* table = model.spring_table.get();
  const double area = physics::static_area_m2(model);
  const double v0 = table ? table->volume_m3(0.0) : model.spring.static_volume_m3;
  const double volume_slope = table ? table->volume_slope_m3_m(0.0) : area;
  const double area_stiffness =
      table ? (p0 - model.gas.atmospheric_pressure_Pa) * table->effective_area_slope_m2_m(0.0)
            : 0.0;

  // Suspension force on the body as a row on z: −Ka ζ − Ca ζ' + A p (+ (P0 − Patm) A'(0) ζ).
  Eigen::Matrix<double, 1, 5> suspension;
  suspension << -ka + area_stiffness, -ca, ka - area_stiffness, ca, area;

  a_c.setZero();
  a_c(kBodyPosition, kBodyVelocity) = 1.0;
  a_c.row(kBodyVelocity) = suspension / mb;
  a_c(kWheelPosition, kWheelVelocity) = 1.0;
  a_c.row(kWheelVelocity) = -suspension / mus;
  a_c(kWheelVelocity, kWheelPosition) -= kt / mus;
  // p' = (k R T / V0) ṁ − (k P0 A / V0) (x2 − x4), with dV/dζ(0) for A.
  const double volume_gain = k * p0 * volume_slope / v0;
  a_c(kPressure, kBodyVelocity) = -volume_gain;
  a_c(kPressure, kWheelVelocity) = volume_gain;

  b_c.setZero();
  b_c(kPressure) = k * rt / v0;

  c_y.setZero();
  c_y.row(0) = suspension / mb;  // body acceleration
  c_y(1, kBodyPosition) = 1.0;   // travel ζ = x1 − x3
  c_y(1, kWheelPosition) = -1.0;
  c_y(2, kWheelPosition) = 1.0;  // tyre deflection, the road unknown
  c_y(3, kBodyVelocity) = 1.0;   // body velocity
}

LqrDesign design_lqr(const physics::ActivePlantParams& model, const LqrWeights& weights,
                     double sample_rate_Hz) {
  require_weight(weights.body_accel, "body_accel");
  require_weight(weights.travel, "travel");
  require_weight(weights.tyre_deflection, "tyre_deflection");
  require_weight(weights.body_velocity, "body_velocity");
  require(std::isfinite(weights.mass_flow) && weights.mass_flow > 0.0,
          "weight mass_flow = " + std::to_string(weights.mass_flow) + " must be finite and > 0");
  require(std::isfinite(sample_rate_Hz) && sample_rate_Hz > 0.0,
          "sample_rate_Hz = " + std::to_string(sample_rate_Hz) + " must be finite and > 0 Hz");

  LqrDesign d;
  d.sample_period_s = 1.0 / sample_rate_Hz;
  linear_model(model, d.a_c, d.b_c, d.c_y);
  const Eigen::Vector4d w(weights.body_accel, weights.travel, weights.tyre_deflection,
                          weights.body_velocity);
  // Dy = 0: y = Cy z.
  d.q_c = d.c_y.transpose() * w.asDiagonal() * d.c_y;
  d.n_c.setZero();
  d.r_c = weights.mass_flow;

  // The same in scaled coordinates z = S z̃, ṁ = s_u ũ.
  const auto s = kStateScale.asDiagonal();
  const auto s_inv = kStateScale.cwiseInverse().asDiagonal();
  const LqrStateMatrix a_s = s_inv * d.a_c * s;
  const LqrInputMatrix b_s = s_inv * d.b_c * kInputScale;
  Augmented a_bar = Augmented::Zero();
  a_bar.topLeftCorner<kStates, kStates>() = a_s;
  a_bar.topRightCorner<kStates, 1>() = b_s;
  Augmented q_bar = Augmented::Zero();
  q_bar.topLeftCorner<kStates, kStates>() = s * d.q_c * s;
  q_bar.topRightCorner<kStates, 1>() = s * d.n_c * kInputScale;
  q_bar.bottomLeftCorner<1, kStates>() = q_bar.topRightCorner<kStates, 1>().transpose();
  q_bar(kStates, kStates) = d.r_c * kInputScale * kInputScale;

  // Van Loan: exp([−Āᵀ Q̄; 0 Ā] T) = [F11 F12; 0 F22], F22 = e^{ĀT}, ∫ e^{Āᵀs} Q̄ e^{Ās} ds = F22ᵀ
  // F12.
  VanLoan van_loan = VanLoan::Zero();
  van_loan.topLeftCorner<kAugmented, kAugmented>() = -a_bar.transpose();
  van_loan.topRightCorner<kAugmented, kAugmented>() = q_bar;
  van_loan.bottomRightCorner<kAugmented, kAugmented>() = a_bar;
  const VanLoan exponential = (van_loan * d.sample_period_s).exp();
  const Augmented f22 = exponential.bottomRightCorner<kAugmented, kAugmented>();
  Augmented weights_d = f22.transpose() * exponential.topRightCorner<kAugmented, kAugmented>();
  weights_d = 0.5 * (weights_d + weights_d.transpose()).eval();

  const LqrStateMatrix ad_s = f22.topLeftCorner<kStates, kStates>();
  const LqrInputMatrix bd_s = f22.topRightCorner<kStates, 1>();
  const LqrStateMatrix qd_s = weights_d.topLeftCorner<kStates, kStates>();
  const LqrInputMatrix nd_s = weights_d.topRightCorner<kStates, 1>();
  const double rd_s = weights_d(kStates, kStates);

  // Remove the cross term, solve, and form the gain, all scaled.
  const LqrStateMatrix a_hat = ad_s - bd_s * nd_s.transpose() / rd_s;
  const LqrStateMatrix q_hat = qd_s - nd_s * nd_s.transpose() / rd_s;
  const LqrStateMatrix g = bd_s * bd_s.transpose() / rd_s;
  const LqrStateMatrix p_s =
      solve_dare_doubling(a_hat, g, 0.5 * (q_hat + q_hat.transpose()), d.doubling_iterations);
  const double gram = rd_s + bd_s.dot(p_s * bd_s);
  const Eigen::Matrix<double, 1, kStates> k_s =
      (bd_s.transpose() * p_s * ad_s + nd_s.transpose()) / gram;

  // Back to SI: Ad = S Ãd S⁻¹, Bd = S B̃d / s_u, Qd = S⁻¹ Q̃d S⁻¹, Nd = S⁻¹ Ñd / s_u,
  // Rd = R̃d / s_u², P = S⁻¹ P̃ S⁻¹, K = s_u K̃ S⁻¹.
  d.a_d = s * ad_s * s_inv;
  d.b_d = s * bd_s / kInputScale;
  d.q_d = s_inv * qd_s * s_inv;
  d.n_d = s_inv * nd_s / kInputScale;
  d.r_d = rd_s / (kInputScale * kInputScale);
  d.p = s_inv * p_s * s_inv;
  d.k = kInputScale * k_s * s_inv;

  const LqrStateMatrix closed_loop = ad_s - bd_s * k_s;
  d.closed_loop_eigenvalues = closed_loop.eigenvalues();
  return d;
}

LqrStateMatrix dare_residual(const LqrDesign& d, const LqrStateMatrix& x) {
  const Eigen::Matrix<double, 1, kStates> coupling =
      d.b_d.transpose() * x * d.a_d + d.n_d.transpose();
  const double gram = d.r_d + d.b_d.dot(x * d.b_d);
  return d.a_d.transpose() * x * d.a_d - x - coupling.transpose() * coupling / gram + d.q_d;
}

LqrController::LqrController(const physics::ActivePlantParams& model, const LqrWeights& weights,
                             double sample_rate_Hz, double max_command_V)
    : model_(model),
      design_(design_lqr(model, weights, sample_rate_Hz)),
      max_command_V_(max_command_V),
      static_pressure_Pa_(physics::static_pressure_Pa(model)) {
  require(std::isfinite(max_command_V) && max_command_V > 0.0,
          "max_command_V = " + std::to_string(max_command_V) + " must be finite and > 0 V");
}

ControlDecision LqrController::step(const Measurement& measured, double /*dt_s*/) {
  const physics::ActiveState& x = measured.x;
  follow_supply_pressure(model_.valve, measured);
  const double mass_flow =
      -(design_.k(kBodyPosition) * x[kBodyPosition] + design_.k(kBodyVelocity) * x[kBodyVelocity] +
        design_.k(kWheelPosition) * x[kWheelPosition] +
        design_.k(kWheelVelocity) * x[kWheelVelocity] +
        design_.k(kPressure) * (x[kPressure] - static_pressure_Pa_));
  ControlDecision decision;
  decision.desired_mass_flow_kg_s = mass_flow;
  const InvertedCommand inverted = invert_valve(model_.valve, model_.gas, mass_flow, x[kPressure]);
  if (!inverted.feasible || !std::isfinite(inverted.command_V)) {
    // No opening gives the flow (no pressure drop the right way): keep the valve shut.
    decision.command_V = 0.0;
    decision.saturated = true;
    return decision;
  }
  decision.command_V = clip_command(inverted.command_V, max_command_V_);
  decision.saturated = decision.command_V != inverted.command_V;
  return decision;
}

}  // namespace airsusp::control
