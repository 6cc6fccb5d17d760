#include "airsusp/control/lqr.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "airsusp/control/controller_choice.hpp"
#include "airsusp/control/valve_inversion.hpp"

namespace airsusp::control {

using physics::kBodyPosition;
using physics::kBodyVelocity;
using physics::kPressure;
using physics::kWheelPosition;
using physics::kWheelVelocity;

namespace {

constexpr int kStates = 5;

/// Scales of the state and the input that make the design's matrices O(1): 1 cm, 0.1 m/s,
/// 1 cm, 0.1 m/s, 0.1 bar, and for the spool's flow 1 g/s and its rate 0.3 kg/s²; 1 g/s of
/// input. x = S x̃, ṁ = s_u ũ.
constexpr double kStateScale[7] = {1.0e-2, 1.0e-1, 1.0e-2, 1.0e-1, 1.0e4, 1.0e-3, 0.3};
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
Eigen::MatrixXd solve_dare_doubling(const Eigen::MatrixXd& a_hat, const Eigen::MatrixXd& g,
                                    const Eigen::MatrixXd& q_hat, int& iterations) {
  const Eigen::Index n = a_hat.rows();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd a = a_hat;
  Eigen::MatrixXd gk = g;
  Eigen::MatrixXd h = q_hat;
  for (iterations = 1; iterations <= kMaxDoublingIterations; ++iterations) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> w(identity + gk * h);
    const Eigen::MatrixXd w_a = w.solve(a);   // (I + G H)⁻¹ A
    const Eigen::MatrixXd w_g = w.solve(gk);  // (I + G H)⁻¹ G
    const Eigen::MatrixXd h_next = h + a.transpose() * h * w_a;
    gk = gk + a * w_g * a.transpose();
    a = a * w_a;
    // Keep the iterates symmetric against rounding.
    gk = 0.5 * (gk + gk.transpose()).eval();
    const Eigen::MatrixXd h_sym = 0.5 * (h_next + h_next.transpose());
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

LqrDesign design_lqr(const DesignModel& design, const LqrWeights& weights) {
  require_weight(weights.body_accel, "body_accel");
  require_weight(weights.travel, "travel");
  require_weight(weights.tyre_deflection, "tyre_deflection");
  require_weight(weights.body_velocity, "body_velocity");
  require_weight(weights.flow_rate, "flow_rate");
  require(std::isfinite(weights.mass_flow) && weights.mass_flow > 0.0,
          "weight mass_flow = " + std::to_string(weights.mass_flow) + " must be finite and > 0");
  const double sample_rate_Hz = design.sample_rate_Hz;
  require(std::isfinite(sample_rate_Hz) && sample_rate_Hz > 0.0,
          "sample_rate_Hz = " + std::to_string(sample_rate_Hz) + " must be finite and > 0 Hz");
  require(design.delay_samples >= 0 && design.delay_samples <= kMaxDesignDelaySamples,
          "delay_samples = " + std::to_string(design.delay_samples) + " must be in [0, " +
              std::to_string(kMaxDesignDelaySamples) + "]");

  LqrDesign d;
  d.sample_period_s = 1.0 / sample_rate_Hz;
  d.delay_samples = design.delay_samples;
  d.spool_states = design.spool ? 2 : 0;
  const int n = kStates + d.spool_states;

  LqrStateMatrix a5;
  LqrInputMatrix b5;
  Eigen::Matrix<double, 4, 5> c5;
  linear_model(design.plant, a5, b5, c5);
  d.a_c = Eigen::MatrixXd::Zero(n, n);
  d.b_c = Eigen::VectorXd::Zero(n);
  d.c_y = Eigen::MatrixXd::Zero(4, n);
  d.a_c.topLeftCorner<kStates, kStates>() = a5;
  d.c_y.leftCols<kStates>() = c5;
  if (design.spool) {
    // The spool between the commanded flow and the flow: q̈ = ωn² (ṁ_c − q) − 2 ζ ωn q̇.
    const double wn = 2.0 * M_PI * design.spool->natural_frequency_Hz;
    const double zeta = design.spool->damping_ratio;
    require(std::isfinite(wn) && wn > 0.0 && std::isfinite(zeta) && zeta > 0.0,
            "the spool needs a natural frequency > 0 and a damping ratio > 0");
    d.a_c.block<kStates, 1>(0, kStates) = b5;  // p' = (k R T / V0) q
    d.a_c(kStates, kStates + 1) = 1.0;
    d.a_c(kStates + 1, kStates) = -wn * wn;
    d.a_c(kStates + 1, kStates + 1) = -2.0 * zeta * wn;
    d.b_c(kStates + 1) = wn * wn;
  } else {
    d.b_c.head<kStates>() = b5;
  }
  const Eigen::Vector4d w(weights.body_accel, weights.travel, weights.tyre_deflection,
                          weights.body_velocity);
  // Dy = 0: y = Cy x.
  d.q_c = d.c_y.transpose() * w.asDiagonal() * d.c_y;
  if (design.spool) d.q_c(kStates + 1, kStates + 1) += weights.flow_rate;
  d.n_c = Eigen::VectorXd::Zero(n);
  d.r_c = weights.mass_flow;

  // The same in scaled coordinates x = S x̃, ṁ = s_u ũ.
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) scale(i) = kStateScale[i];
  const auto s = scale.asDiagonal();
  const auto s_inv = scale.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd a_s = s_inv * d.a_c * s;
  const Eigen::VectorXd b_s = s_inv * d.b_c * kInputScale;
  const int m = n + 1;
  Eigen::MatrixXd a_bar = Eigen::MatrixXd::Zero(m, m);
  a_bar.topLeftCorner(n, n) = a_s;
  a_bar.topRightCorner(n, 1) = b_s;
  Eigen::MatrixXd q_bar = Eigen::MatrixXd::Zero(m, m);
  q_bar.topLeftCorner(n, n) = s * d.q_c * s;
  q_bar.topRightCorner(n, 1) = s * d.n_c * kInputScale;
  q_bar.bottomLeftCorner(1, n) = q_bar.topRightCorner(n, 1).transpose();
  q_bar(n, n) = d.r_c * kInputScale * kInputScale;

  // Van Loan: exp([−Āᵀ Q̄; 0 Ā] T) = [F11 F12; 0 F22], F22 = e^{ĀT}, ∫ e^{Āᵀs} Q̄ e^{Ās} ds = F22ᵀ
  // F12.
  Eigen::MatrixXd van_loan = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  van_loan.topLeftCorner(m, m) = -a_bar.transpose();
  van_loan.topRightCorner(m, m) = q_bar;
  van_loan.bottomRightCorner(m, m) = a_bar;
  const Eigen::MatrixXd exponential = (van_loan * d.sample_period_s).exp();
  const Eigen::MatrixXd f22 = exponential.bottomRightCorner(m, m);
  Eigen::MatrixXd weights_d = f22.transpose() * exponential.topRightCorner(m, m);
  weights_d = 0.5 * (weights_d + weights_d.transpose()).eval();

  const Eigen::MatrixXd ad_s = f22.topLeftCorner(n, n);
  const Eigen::VectorXd bd_s = f22.topRightCorner(n, 1);
  const Eigen::MatrixXd qd_s = weights_d.topLeftCorner(n, n);
  const Eigen::VectorXd nd_s = weights_d.topRightCorner(n, 1);
  const double rd_s = weights_d(n, n);

  // Remove the cross term, solve, and form the gain, all scaled.
  const Eigen::MatrixXd a_hat = ad_s - bd_s * nd_s.transpose() / rd_s;
  const Eigen::MatrixXd q_hat = qd_s - nd_s * nd_s.transpose() / rd_s;
  const Eigen::MatrixXd g = bd_s * bd_s.transpose() / rd_s;
  const Eigen::MatrixXd p_s =
      solve_dare_doubling(a_hat, g, 0.5 * (q_hat + q_hat.transpose()), d.doubling_iterations);
  const double gram = rd_s + bd_s.dot(p_s * bd_s);
  const Eigen::RowVectorXd k_s = (bd_s.transpose() * p_s * ad_s + nd_s.transpose()) / gram;

  // Back to SI: Ad = S Ãd S⁻¹, Bd = S B̃d / s_u, Qd = S⁻¹ Q̃d S⁻¹, Nd = S⁻¹ Ñd / s_u,
  // Rd = R̃d / s_u², P = S⁻¹ P̃ S⁻¹, K = s_u K̃ S⁻¹.
  d.a_d = s * ad_s * s_inv;
  d.b_d = s * bd_s / kInputScale;
  d.q_d = s_inv * qd_s * s_inv;
  d.n_d = s_inv * nd_s / kInputScale;
  d.r_d = rd_s / (kInputScale * kInputScale);
  d.p = s_inv * p_s * s_inv;
  d.k = kInputScale * k_s * s_inv;

  const Eigen::MatrixXd closed_loop = ad_s - bd_s * k_s;
  d.closed_loop_eigenvalues = closed_loop.eigenvalues();
  return d;
}

namespace {

/// The design model of a plant without spool or delay, at `sample_rate_Hz`.
DesignModel plain_design(const physics::ActivePlantParams& model, double sample_rate_Hz) {
  DesignModel design;
  design.plant = model;
  design.sample_rate_Hz = sample_rate_Hz;
  return design;
}

}  // namespace

LqrDesign design_lqr(const physics::ActivePlantParams& model, const LqrWeights& weights,
                     double sample_rate_Hz) {
  return design_lqr(plain_design(model, sample_rate_Hz), weights);
}

Eigen::MatrixXd dare_residual(const LqrDesign& d, const Eigen::MatrixXd& x) {
  const Eigen::RowVectorXd coupling = d.b_d.transpose() * x * d.a_d + d.n_d.transpose();
  const double gram = d.r_d + d.b_d.dot(x * d.b_d);
  return d.a_d.transpose() * x * d.a_d - x - coupling.transpose() * coupling / gram + d.q_d;
}

LqrController::LqrController(const DesignModel& design, const LqrWeights& weights,
                             double max_command_V, double levelling_time_s)
    : model_(design.plant),
      design_(design_lqr(design, weights)),
      max_command_V_(max_command_V),
      static_pressure_Pa_(physics::static_pressure_Pa(design.plant)),
      load_(levelling_gain_Pa_m_s(design.plant, levelling_time_s)),
      predicted_(Eigen::VectorXd::Zero(design_.a_d.rows())),
      scratch_(Eigen::VectorXd::Zero(design_.a_d.rows())) {
  require(std::isfinite(max_command_V) && max_command_V > 0.0,
          "max_command_V = " + std::to_string(max_command_V) + " must be finite and > 0 V");
  require(levelling_time_s > 0.0,
          "levelling_time_s = " + std::to_string(levelling_time_s) + " must be > 0 s");
}

LqrController::LqrController(const physics::ActivePlantParams& model, const LqrWeights& weights,
                             double sample_rate_Hz, double max_command_V, double levelling_time_s)
    : LqrController(plain_design(model, sample_rate_Hz), weights, max_command_V, levelling_time_s) {
}

void LqrController::reset() {
  load_.reset();
  spool_flow_ = 0.0;
  spool_flow_rate_ = 0.0;
  past_flows_.fill(0.0);
  ring_head_ = 0;
}

int LqrController::state_size() const { return 1 + design_.spool_states + design_.delay_samples; }

void LqrController::get_state(double* out) const {
  out[0] = load_.estimate_Pa();
  int i = 1;
  if (design_.spool_states > 0) {
    out[i++] = spool_flow_;
    out[i++] = spool_flow_rate_;
  }
  const int delay = design_.delay_samples;
  for (int j = 0; j < delay; ++j)
    out[i++] = past_flows_[static_cast<std::size_t>((ring_head_ + j) % delay)];
}

void LqrController::set_state(const double* in) {
  load_.set_estimate_Pa(in[0]);
  int i = 1;
  if (design_.spool_states > 0) {
    spool_flow_ = in[i++];
    spool_flow_rate_ = in[i++];
  }
  ring_head_ = 0;
  for (int j = 0; j < design_.delay_samples; ++j)
    past_flows_[static_cast<std::size_t>(j)] = in[i++];
}

void LqrController::state_scales(double* out) const {
  out[0] = 1.0e4;
  int i = 1;
  if (design_.spool_states > 0) {
    out[i++] = kStateScale[5];
    out[i++] = kStateScale[6];
  }
  for (int j = 0; j < design_.delay_samples; ++j) out[i++] = kInputScale;
}

ControlDecision LqrController::step(const Measurement& measured, double dt_s) {
  const physics::ActiveState& x = measured.x;
  follow_supply_pressure(model_.valve, measured);
  const double static_pressure = load_.value(x[kPressure]);
  // The state of D samples ago, as measured, with the spool model's state of then.
  Eigen::VectorXd& state = predicted_;
  state(kBodyPosition) = x[kBodyPosition];
  state(kBodyVelocity) = x[kBodyVelocity];
  state(kWheelPosition) = x[kWheelPosition];
  state(kWheelVelocity) = x[kWheelVelocity];
  state(kPressure) = x[kPressure] - static_pressure;
  if (design_.spool_states > 0) {
    state(kStates) = spool_flow_;
    state(kStates + 1) = spool_flow_rate_;
  }
  // Predicted to now with the flows commanded since.
  const int delay = design_.delay_samples;
  for (int j = 0; j < delay; ++j) {
    scratch_.noalias() = design_.a_d * state;
    state =
        scratch_ + design_.b_d * past_flows_[static_cast<std::size_t>((ring_head_ + j) % delay)];
  }
  const double mass_flow = -design_.k.dot(state);

  ControlDecision decision;
  decision.desired_mass_flow_kg_s = mass_flow;
  const InvertedCommand inverted = invert_valve(model_.valve, model_.gas, mass_flow, x[kPressure]);
  double applied = 0.0;
  if (!inverted.feasible || !std::isfinite(inverted.command_V)) {
    // No opening gives the flow (no pressure drop the right way): keep the valve shut.
    decision.command_V = 0.0;
    decision.saturated = true;
  } else {
    decision.command_V = clip_command(inverted.command_V, max_command_V_);
    decision.saturated = decision.command_V != inverted.command_V;
    applied =
        inverted.command_V == 0.0 ? 0.0 : mass_flow * (decision.command_V / inverted.command_V);
  }

  // The spool model advances from D samples ago with the oldest flow; the memory shifts.
  const double oldest = delay > 0 ? past_flows_[static_cast<std::size_t>(ring_head_)] : applied;
  if (design_.spool_states > 0) {
    const double q = spool_flow_;
    const double q_rate = spool_flow_rate_;
    spool_flow_ = design_.a_d(kStates, kStates) * q + design_.a_d(kStates, kStates + 1) * q_rate +
                  design_.b_d(kStates) * oldest;
    spool_flow_rate_ = design_.a_d(kStates + 1, kStates) * q +
                       design_.a_d(kStates + 1, kStates + 1) * q_rate +
                       design_.b_d(kStates + 1) * oldest;
  }
  if (delay > 0) {
    past_flows_[static_cast<std::size_t>(ring_head_)] = applied;
    ring_head_ = (ring_head_ + 1) % delay;
  }
  load_.advance(x[kBodyPosition] - x[kWheelPosition], dt_s);
  return decision;
}

ControllerEntry lqr_entry() {
  using P = LqrParams;
  const ParameterRange non_negative = ParameterRange::non_negative();
  ControllerEntry e;
  e.name = "lqr";
  e.description = "LQR on the linearised plant, weights of its cost (docs/controllers.md)";
  e.defaults = P{};
  e.parameters = {
      parameter<P>("body_accel", "1/(m/s^2)^2", "weight of the body acceleration", non_negative,
                   [](P& p) -> double& { return p.weights.body_accel; }),
      parameter<P>("travel", "1/m^2", "weight of the travel", non_negative,
                   [](P& p) -> double& { return p.weights.travel; }),
      parameter<P>("tyre_deflection", "1/m^2", "weight of the wheel displacement", non_negative,
                   [](P& p) -> double& { return p.weights.tyre_deflection; }),
      parameter<P>("body_velocity", "1/(m/s)^2", "weight of the body velocity", non_negative,
                   [](P& p) -> double& { return p.weights.body_velocity; }),
      parameter<P>("mass_flow", "1/(kg/s)^2", "weight of the commanded mass flow (the input)",
                   ParameterRange::positive(), [](P& p) -> double& { return p.weights.mass_flow; }),
      parameter<P>("flow_rate", "1/(kg/s^2)^2",
                   "weight of the rate of the flow the spool passes (with a spool model)",
                   non_negative, [](P& p) -> double& { return p.weights.flow_rate; }),
      parameter<P>("max_command_V", "V", "the command is clipped to +-this",
                   ParameterRange::positive(), &P::max_command_V),
  };
  e.make = [](const DesignModel& design, const ControllerChoice& choice, const BacksteppingGains&,
              const RoadAdaptationParams&) -> std::unique_ptr<Controller> {
    const P& p = choice.params<P>();
    return std::make_unique<LqrController>(design, p.weights, p.max_command_V,
                                           choice.levelling_time_s);
  };
  return e;
}

}  // namespace airsusp::control
