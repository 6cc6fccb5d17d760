#include "airsusp/analysis/linear_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <unsupported/Eigen/MatrixFunctions>

#include "airsusp/analysis/balance.hpp"
#include "airsusp/physics/spool.hpp"

namespace airsusp::analysis {

namespace {

using physics::kPressure;

constexpr int kMeasured = 5;  // x1, x2, x3, x4, P
/// Finite-difference scales of the measured state: 1 cm, 0.1 m/s, 1 cm, 0.1 m/s, 0.1 bar.
constexpr double kMeasuredScale[kMeasured] = {1e-2, 1e-1, 1e-2, 1e-1, 1e4};
constexpr double kRelativeStep = 1e-4;

double side_sign(ValveSide side) { return side == ValveSide::kCharging ? 1.0 : -1.0; }

/// The plant in continuous time about its static point: (A, B, state names), the flow gain
/// ∂ṁ/∂u of its valve on `side`.
struct ContinuousPlant {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  std::vector<std::string> names;
  double flow_gain_kg_sV = 0.0;
};

ContinuousPlant continuous_plant(const sim::RunSetup& setup, ValveSide side) {
  const physics::ActivePlant plant(setup.active);
  physics::ActiveState x{0.0, 0.0, 0.0, 0.0, plant.static_pressure()};
  physics::PlantInputs inputs;
  if (setup.reservoir) inputs.supply_pressure_Pa = setup.reservoir->initial_pressure_Pa;
  // A command of the side's sign too small to move anything picks the branch's slope.
  const double command = side_sign(side) * 1e-12;
  const physics::ActivePlantJacobian j = plant.jacobian(x, command, inputs);
  const bool spool = setup.spool_dynamics && setup.ecu.sampled;
  const int n = spool ? 7 : 5;
  ContinuousPlant out;
  out.a = Eigen::MatrixXd::Zero(n, n);
  out.b = Eigen::VectorXd::Zero(n);
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 5; ++c) {
      out.a(r, c) = j.d_state[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
    }
  }
  out.names = {"x1_m", "x2_m_s", "x3_m", "x4_m_s", "P_Pa"};
  out.flow_gain_kg_sV = j.mass_flow.d_command_kg_sV;
  if (!spool) {
    for (int r = 0; r < 5; ++r) out.b(r) = j.d_command[static_cast<std::size_t>(r)];
    return out;
  }
  // The spool: s'' = ωn² (u − s) − 2 ζ ωn s'; the orifice sees s (slope 1 inside ±umax).
  const auto ds = physics::spool_jacobian(setup.valve_drive);
  for (int r = 0; r < 5; ++r) out.a(r, 5) = j.d_command[static_cast<std::size_t>(r)];
  out.a(5, 5) = ds[0][0];
  out.a(5, 6) = ds[0][1];
  out.a(6, 5) = ds[1][0];
  out.a(6, 6) = ds[1][1];
  out.b(6) = -ds[1][0];  // ωn²
  out.names.emplace_back("s_V");
  out.names.emplace_back("s_rate_V_s");
  return out;
}

/// What one step of the controller gives: its next state and the flow it commands.
struct StepResult {
  Eigen::VectorXd state;
  double mass_flow_kg_s = 0.0;
  double command_V = 0.0;
};

class ControllerProbe {
 public:
  ControllerProbe(control::Controller& controller, const control::Measurement& rest, double dt_s)
      : controller_(controller), rest_(rest), dt_(dt_s), m_(controller.state_size()) {}

  int size() const { return m_; }

  Eigen::VectorXd state() const {
    Eigen::VectorXd s(m_);
    if (m_ > 0) controller_.get_state(s.data());
    return s;
  }

  StepResult step(const Eigen::VectorXd& state, const physics::ActiveState& measured) {
    if (m_ > 0) controller_.set_state(state.data());
    return step(measured);
  }
  /// A step from the state the controller holds.
  StepResult step(const physics::ActiveState& measured) {
    control::Measurement m = rest_;
    m.x = measured;
    m.t_s = static_cast<double>(++samples_) * dt_;
    const control::ControlDecision d = controller_.step(m, dt_);
    return {this->state(), d.desired_mass_flow_kg_s, d.command_V};
  }

 private:
  control::Controller& controller_;
  control::Measurement rest_;
  double dt_;
  int m_;
  long samples_ = 0;
};

void require_finite(const Eigen::MatrixXd& m, const std::string& what) {
  if (!m.allFinite()) throw LinearisationError("linearisation: " + what + " is not finite");
}

}  // namespace

const char* to_string(ValveSide side) {
  return side == ValveSide::kCharging ? "charging" : "venting";
}

LinearLoop linearise_loop(const sim::RunSetup& setup, ValveSide side) {
  if (setup.system != sim::SuspensionSystem::kActive) {
    throw LinearisationError("margins: the passive suspension has no control loop");
  }
  if (!setup.ecu.sampled) {
    throw LinearisationError(
        "margins: the loop is continuous (ecu.sampled: false, the thesis' law as the thesis "
        "ran it); margins are those of a sampled loop: set ecu.sampled: true or "
        "preset: realistic");
  }
  LinearLoop loop;
  loop.side = side;
  loop.sample_period_s = 1.0 / setup.ecu.sample_rate_Hz;
  loop.delay_samples = setup.ecu.delay_samples;
  const double T = loop.sample_period_s;

  // The plant, and its zero-order-hold equivalent: exp([A B; 0 0] T) = [Ad Bd; 0 1].
  const ContinuousPlant plant = continuous_plant(setup, side);
  const int n = static_cast<int>(plant.a.rows());
  loop.plant_states = plant.names;
  loop.plant_a = plant.a;
  loop.plant_b = plant.b;
  loop.plant_flow_gain_kg_sV = plant.flow_gain_kg_sV;
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
  augmented.topLeftCorner(n, n) = plant.a;
  augmented.topRightCorner(n, 1) = plant.b;
  // Balanced first: the exponential is then accurate entry by entry (balance.hpp).
  const BalancedMatrix balanced = balance(augmented * T);
  const Eigen::MatrixXd held = balanced.scale.asDiagonal() * balanced.matrix.exp() *
                               balanced.scale.cwiseInverse().asDiagonal();
  loop.plant_ad = held.topLeftCorner(n, n);
  loop.plant_bd = held.topRightCorner(n, 1);
  require_finite(loop.plant_ad, "the sampled plant");
  // The road through the tyre: Mus x4' ∋ Kt r.
  loop.plant_road = Eigen::VectorXd::Zero(n);
  loop.plant_road(physics::kWheelVelocity) =
      setup.active.car.tyre_stiffness_N_m / setup.active.car.unsprung_mass_kg;

  // The controller about its rest at the static measurement.
  std::unique_ptr<control::Controller> controller = control::make_controller(
      setup.controller, sim::design_model_of(setup), setup.gains, setup.adaptation);
  const double p0 = physics::ActivePlant(setup.active).static_pressure();
  control::Measurement rest;
  rest.x = {0.0, 0.0, 0.0, 0.0, p0};
  if (setup.reservoir) rest.supply_pressure_Pa = setup.reservoir->initial_pressure_Pa;
  controller->reset();
  ControllerProbe probe(*controller, rest, T);
  const int m = probe.size();
  // From reset, a few samples at the static measurement: the law's rest.
  for (int k = 0; k < 3; ++k) probe.step(rest.x);
  const Eigen::VectorXd xi = probe.state();
  const StepResult again = probe.step(rest.x);
  std::vector<double> scales(static_cast<std::size_t>(m), 1.0);
  if (m > 0) controller->state_scales(scales.data());
  for (int i = 0; i < m; ++i) {
    const double tolerance = 1e-9 * (std::fabs(xi(i)) + scales[static_cast<std::size_t>(i)]);
    if (!(std::fabs(again.state(i) - xi(i)) <= tolerance)) {
      throw LinearisationError(fmt::format(
          "margins: the {} controller is not at rest at the static point: its state {} moves "
          "from {:.6g} to {:.6g} in one sample",
          controller->name(), i, xi(i), again.state(i)));
    }
  }
  if (!(std::fabs(again.mass_flow_kg_s) <= 1e-12)) {
    throw LinearisationError(
        fmt::format("margins: the {} controller is not at rest at the static point: it commands "
                    "{:.4g} kg/s there",
                    controller->name(), again.mass_flow_kg_s));
  }

  loop.controller_states = m;
  loop.controller_a = Eigen::MatrixXd::Zero(m, m);
  loop.controller_b = Eigen::MatrixXd::Zero(m, kMeasured);
  loop.controller_c = Eigen::RowVectorXd::Zero(m);
  loop.controller_d = Eigen::RowVectorXd::Zero(kMeasured);
  for (int j = 0; j < m; ++j) {
    const double h = kRelativeStep * (std::fabs(xi(j)) + scales[static_cast<std::size_t>(j)]);
    Eigen::VectorXd up = xi;
    Eigen::VectorXd down = xi;
    up(j) += h;
    down(j) -= h;
    const StepResult a = probe.step(up, rest.x);
    const StepResult b = probe.step(down, rest.x);
    loop.controller_a.col(j) = (a.state - b.state) / (2.0 * h);
    loop.controller_c(j) = (a.mass_flow_kg_s - b.mass_flow_kg_s) / (2.0 * h);
  }
  for (int i = 0; i < kMeasured; ++i) {
    const double h = kRelativeStep * kMeasuredScale[i];
    physics::ActiveState up = rest.x;
    physics::ActiveState down = rest.x;
    up[static_cast<std::size_t>(i)] += h;
    down[static_cast<std::size_t>(i)] -= h;
    const StepResult a = probe.step(xi, up);
    const StepResult b = probe.step(xi, down);
    if (m > 0) loop.controller_b.col(i) = (a.state - b.state) / (2.0 * h);
    loop.controller_d(i) = (a.mass_flow_kg_s - b.mass_flow_kg_s) / (2.0 * h);
  }
  require_finite(loop.controller_a, "the controller's state matrix");
  require_finite(loop.controller_b, "the controller's input matrix");
  require_finite(loop.controller_c, "the controller's output row");
  require_finite(loop.controller_d, "the controller's feedthrough");

  // The law's inversion slope on this side: volts per kg/s of a small flow of the side's
  // sign, asked through the input that moves the flow most.
  {
    int best = 0;
    double best_gain = 0.0;
    for (int i = 0; i < kMeasured; ++i) {
      const double g = std::fabs(loop.controller_d(i)) * kMeasuredScale[i];
      if (g > best_gain) {
        best_gain = g;
        best = i;
      }
    }
    const double flow = side_sign(side) * 1e-7;  // kg/s
    double ratio = std::numeric_limits<double>::quiet_NaN();
    if (best_gain > 0.0) {
      physics::ActiveState y = rest.x;
      y[static_cast<std::size_t>(best)] += flow / loop.controller_d(best);
      const StepResult r = probe.step(xi, y);
      if (r.mass_flow_kg_s != 0.0) ratio = r.command_V / r.mass_flow_kg_s;
    } else {
      for (int j = 0; j < m && std::isnan(ratio); ++j) {
        if (loop.controller_c(j) == 0.0) continue;
        Eigen::VectorXd s = xi;
        s(j) += flow / loop.controller_c(j);
        const StepResult r = probe.step(s, rest.x);
        if (r.mass_flow_kg_s != 0.0) ratio = r.command_V / r.mass_flow_kg_s;
      }
    }
    if (!(std::isfinite(ratio) && ratio > 0.0)) {
      throw LinearisationError(fmt::format(
          "margins: the {} controller gives no finite command for a small {} flow at the "
          "static point (its valve inversion there is {:.4g} V per kg/s)",
          controller->name(), to_string(side), ratio));
    }
    loop.controller_inversion_V_kg_s = ratio;
  }

  // The open loop broken at the valve command, without the delay: z = (x, ξ), the law fed
  // y_k. The delay, the same d samples on every measured channel of a loop with one input,
  // is the factor z^{−d} of L; in the closed loop it is a chain of d past commands.
  const int d = loop.delay_samples;
  const int size = n + m;
  loop.open_a = Eigen::MatrixXd::Zero(size, size);
  loop.open_a.topLeftCorner(n, n) = loop.plant_ad;
  if (m > 0) {
    loop.open_a.block(n, 0, m, kMeasured) = loop.controller_b;
    loop.open_a.block(n, n, m, m) = loop.controller_a;
  }
  loop.open_b = Eigen::VectorXd::Zero(size);
  loop.open_b.head(n) = loop.plant_bd;
  loop.open_c = Eigen::RowVectorXd::Zero(size);
  loop.open_c.head(kMeasured) = loop.controller_inversion_V_kg_s * loop.controller_d;
  if (m > 0) loop.open_c.segment(n, m) = loop.controller_inversion_V_kg_s * loop.controller_c;
  // Closed: (z, w_1, …, w_d) with w_i = u_c of i samples ago and the plant driven by w_d.
  loop.closed_a = Eigen::MatrixXd::Zero(size + d, size + d);
  if (d == 0) {
    loop.closed_a = loop.open_a + loop.open_b * loop.open_c;
  } else {
    loop.closed_a.topLeftCorner(size, size) = loop.open_a;
    loop.closed_a.block(0, size + d - 1, size, 1) = loop.open_b;
    loop.closed_a.block(size, 0, 1, size) = loop.open_c;
    for (int i = 1; i < d; ++i) loop.closed_a(size + i, size + i - 1) = 1.0;
  }
  return loop;
}

std::complex<double> loop_response(const LinearLoop& loop, double frequency_Hz) {
  const std::complex<double> z = std::polar(1.0, 2.0 * M_PI * frequency_Hz * loop.sample_period_s);
  const Eigen::Index n = loop.open_a.rows();
  const Eigen::MatrixXcd shifted =
      z * Eigen::MatrixXcd::Identity(n, n) - loop.open_a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = shifted.partialPivLu().solve(loop.open_b.cast<std::complex<double>>());
  const std::complex<double> delay =
      std::polar(1.0, -2.0 * M_PI * frequency_Hz * loop.sample_period_s * loop.delay_samples);
  return -(loop.open_c.cast<std::complex<double>>() * x)(0) * delay;
}

LoopRoadResponse road_response(const LinearLoop& loop, double frequency_Hz) {
  using Complex = std::complex<double>;
  const double T = loop.sample_period_s;
  const double omega = 2.0 * M_PI * frequency_Hz;
  const Complex s(0.0, omega);
  const Complex z = std::polar(1.0, omega * T);
  const Eigen::Index n = loop.plant_a.rows();
  const Eigen::Index m = loop.controller_states;
  // (sI − M)⁻¹ v solved balanced: with M = D M̂ D⁻¹, it is D (sI − M̂)⁻¹ D⁻¹ v (balance.hpp).
  const auto resolvent = [n](const Eigen::MatrixXd& matrix, Complex at) {
    const BalancedMatrix b = balance(matrix);
    const Eigen::MatrixXcd shifted =
        at * Eigen::MatrixXcd::Identity(n, n) - b.matrix.cast<Complex>();
    return [lu = shifted.partialPivLu(), scale = b.scale](const Eigen::VectorXd& v) {
      const Eigen::VectorXcd scaled = scale.cwiseInverse().cwiseProduct(v).cast<Complex>();
      return Eigen::VectorXcd(scale.cast<Complex>().cwiseProduct(lu.solve(scaled)));
    };
  };
  const auto continuous = resolvent(loop.plant_a, s);
  const Eigen::VectorXcd road_part = continuous(loop.plant_road);
  const Eigen::VectorXcd held = resolvent(loop.plant_ad, z)(loop.plant_bd);
  // K(z): measured (y) to command [V], the law's inversion included.
  Eigen::RowVectorXcd law = loop.controller_d.cast<Complex>();
  if (m > 0) {
    const Eigen::MatrixXcd filter =
        (z * Eigen::MatrixXcd::Identity(m, m) - loop.controller_a.cast<Complex>())
            .partialPivLu()
            .solve(loop.controller_b.cast<Complex>());
    law += loop.controller_c.cast<Complex>() * filter;
  }
  law *= loop.controller_inversion_V_kg_s;
  const Complex delay = std::pow(z, -loop.delay_samples);
  const Complex from_road = (law * road_part.head(kMeasured))(0) * delay;
  const Complex around = (law * held.head(kMeasured))(0) * delay;
  LoopRoadResponse r;
  r.command_V_m = from_road / (1.0 - around);
  const Complex hold = (1.0 - 1.0 / z) / (s * T);
  r.plant_state =
      road_part + continuous(loop.plant_b) * (r.command_V_m * hold);
  return r;
}

}  // namespace airsusp::analysis
