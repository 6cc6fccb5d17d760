// The closed loop as blocks: the layout names every slot with its tolerance and every signal
// the trace records; a loop the simulator never builds (two corners sharing one reservoir)
// is composed from the same blocks and driven by the same driver, conserving the air it
// moves and behaving as one corner with half the reservoir; its Jacobian, assembled through
// the ports, agrees with differences of its right-hand side.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "airsusp/io/scenario_file.hpp"
#include "airsusp/physics/reservoir.hpp"
#include "airsusp/sim/blocks/corner.hpp"
#include "airsusp/sim/blocks/held_command.hpp"
#include "airsusp/sim/blocks/reservoir.hpp"
#include "airsusp/sim/closed_loop.hpp"
#include "airsusp/sim/integrator.hpp"
#include "airsusp/sim/run_driver.hpp"
#include "airsusp/sim/simulation.hpp"

namespace airsusp {
namespace {

using sim::SuspensionSystem;

sim::RunSetup setup_with(const std::vector<io::Override>& overrides, SuspensionSystem system) {
  return io::load_scenario_text("name: loop\n", "<test>", ".", overrides).setup_for(system);
}

std::vector<std::string> slot_names(const sim::StateLayout& layout) {
  std::vector<std::string> names;
  for (const auto& slot : layout.slots()) names.push_back(slot.name);
  return names;
}

TEST(ClosedLoop, TheLayoutNamesEverySlotWithTheToleranceOfItsUnit) {
  sim::RunSetup setup = setup_with({{"preset", "realistic"}, {"supply.reservoir", "true"}},
                                   SuspensionSystem::kActive);
  const auto loop = sim::make_closed_loop(setup);
  const sim::StateLayout& layout = loop->layout();
  EXPECT_EQ(slot_names(layout),
            (std::vector<std::string>{"body_m", "body_vel_m_s", "wheel_m", "wheel_vel_m_s",
                                      "pressure_Pa_abs", "spool_V", "spool_rate_V_s",
                                      "supply_Pa_abs"}));
  const sim::SolverOptions& s = setup.solver;
  EXPECT_EQ(layout.abs_tol(),
            (std::vector<double>{s.abs_tol_position_m, s.abs_tol_velocity_m_s,
                                 s.abs_tol_position_m, s.abs_tol_velocity_m_s,
                                 s.abs_tol_pressure_Pa, 1e-6, 1e-3, s.abs_tol_pressure_Pa}));

  const auto thesis = sim::make_closed_loop(setup_with({}, SuspensionSystem::kActive));
  EXPECT_EQ(slot_names(thesis->layout()),
            (std::vector<std::string>{"body_m", "body_vel_m_s", "wheel_m", "wheel_vel_m_s",
                                      "pressure_Pa_abs", "filter_m"}));
  EXPECT_FALSE(thesis->has_jacobian()) << "the continuous law's Jacobian is left to differences";
  const auto passive = sim::make_closed_loop(setup_with({}, SuspensionSystem::kPassive));
  EXPECT_EQ(passive->size(), 4);
  EXPECT_TRUE(passive->has_jacobian());
}

// The trace's documented columns are exactly the signals the loop's blocks compute: none
// missing (the recorder would throw) and none computed but dropped.
TEST(ClosedLoop, TheTraceColumnsAreTheSignalsOfTheBlocks) {
  struct Case {
    std::vector<io::Override> overrides;
    SuspensionSystem system;
    bool reservoir;
  };
  const std::vector<Case> cases = {
      {{}, SuspensionSystem::kPassive, false},
      {{}, SuspensionSystem::kActive, false},
      {{{"supply.reservoir", "true"}}, SuspensionSystem::kActive, true},
      {{{"preset", "realistic"}}, SuspensionSystem::kActive, false},
      {{{"preset", "realistic"}, {"supply.reservoir", "true"}}, SuspensionSystem::kActive, true},
  };
  for (const Case& c : cases) {
    const auto loop = sim::make_closed_loop(setup_with(c.overrides, c.system));
    std::vector<std::string> signals = {"t_s"};
    for (const auto& signal : loop->layout().signals()) signals.push_back(signal.name);
    std::vector<std::string> columns = sim::trace_columns(c.system, c.reservoir);
    std::sort(signals.begin(), signals.end());
    std::sort(columns.begin(), columns.end());
    EXPECT_EQ(signals, columns) << sim::to_string(c.system) << (c.reservoir ? " with reservoir" : "");
  }
}

/// Two thesis corners with their held commands, sharing one reservoir (or one corner with a
/// reservoir of `volume_m3`).
struct SharedSupply {
  std::unique_ptr<sim::ClosedLoop> loop;
  std::vector<sim::blocks::HeldCommand*> commands;
};

physics::ReservoirParams tank(double volume_m3) {
  physics::ReservoirParams r;
  r.volume_m3 = volume_m3;
  r.initial_pressure_Pa = 10e5;
  r.cut_in_Pa = 2e5;  // the compressor stays off: the tank only drains
  r.cut_out_Pa = 10.5e5;
  return r;
}

SharedSupply corners_on_one_tank(int corners, double volume_m3) {
  const physics::ActivePlantParams plant;
  auto reservoir = std::make_unique<sim::blocks::ReservoirBlock>(
      tank(volume_m3), plant.gas, sim::blocks::ReservoirSettings{"tank", 1e-4});
  std::vector<std::unique_ptr<sim::Block>> parts;
  SharedSupply out;
  for (int i = 0; i < corners; ++i) {
    const std::string name = i == 0 ? "left" : "right";
    sim::blocks::HeldCommandSettings held;
    held.prefix = name;
    held.drive.saturate = true;
    auto command = std::make_unique<sim::blocks::HeldCommand>(held);
    sim::blocks::CornerSettings settings;
    settings.prefix = name;
    auto corner = std::make_unique<sim::blocks::ActiveCorner>(plant, sim::blocks::SegmentInputs{},
                                                              settings);
    corner->connect(*command, reservoir.get());
    out.commands.push_back(command.get());
    parts.push_back(std::move(corner));
    parts.push_back(std::move(command));
  }
  parts.push_back(std::move(reservoir));
  out.loop = std::make_unique<sim::ClosedLoop>(std::move(parts));
  return out;
}

struct Driven {
  sim::DriveOutcome outcome;
  sim::Trace trace;
};

Driven drive(SharedSupply& s, double command_V, double duration_s) {
  for (auto* command : s.commands) command->hold(command_V);
  sim::IntegratorOptions options;
  options.abs_tol = s.loop->layout().abs_tol();
  const auto integrator_owner = sim::make_integrator(*s.loop, options);
  sim::Integrator& integrator = *integrator_owner;
  sim::TraceRecorder recorder;
  sim::RunObserver* observers[] = {&recorder};
  Driven d;
  d.outcome = sim::drive(*s.loop, integrator, {duration_s, 1000.0}, observers);
  d.trace = std::move(recorder.trace());
  return d;
}

TEST(ClosedLoop, TwoCornersShareOneReservoirComposedFromTheSameBlocks) {
  SharedSupply two = corners_on_one_tank(2, 0.005);
  ASSERT_EQ(two.loop->size(), 11);  // 5 per corner and the tank
  const Driven run = drive(two, 0.5, 0.5);
  ASSERT_EQ(run.outcome.status, sim::RunStatus::kOk) << run.outcome.reason;
  // Identical corners on identical roads move alike (to the solver's rounding: the shared
  // Newton matrix is factorised with pivoting, which is not symmetric in the two).
  for (const char* signal : {"body_m", "pressure_Pa_abs", "mass_flow_kg_s", "tyre_force_N"}) {
    const auto& l = run.trace.column(fmt::format("left.{}", signal));
    const auto& r = run.trace.column(fmt::format("right.{}", signal));
    double scale = 0.0;
    for (double v : l) scale = std::max(scale, std::fabs(v));
    for (std::size_t i = 0; i < l.size(); ++i) {
      ASSERT_NEAR(l[i], r[i], 1e-9 * scale) << signal << " at sample " << i;
    }
  }
  // The tank drains by what both valves drew: P_r(0) − P_r(T) = (k R T / V_r) ∫ (ṁ_l + ṁ_r) dt.
  const auto& t = run.trace.column("t_s");
  const auto& left = run.trace.column("left.mass_flow_kg_s");
  const auto& right = run.trace.column("right.mass_flow_kg_s");
  const auto& supply = run.trace.column("tank.supply_Pa_abs");
  double drawn_kg = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    drawn_kg += 0.5 * (t[i] - t[i - 1]) * (left[i] + left[i - 1] + right[i] + right[i - 1]);
  }
  const physics::GasParams gas;
  const double per_kg = physics::reservoir_rate_per_flow_Pa_kg(tank(0.005), gas);
  const double drop_Pa = supply.front() - supply.back();
  EXPECT_GT(drawn_kg, 1e-4) << "the valves drew air";
  EXPECT_NEAR(drop_Pa, -per_kg * drawn_kg, 1e-4 * drop_Pa);

  // Two corners on a tank behave as one corner on half the tank.
  SharedSupply one = corners_on_one_tank(1, 0.0025);
  const Driven single = drive(one, 0.5, 0.5);
  ASSERT_EQ(single.outcome.status, sim::RunStatus::kOk) << single.outcome.reason;
  const auto& p_two = run.trace.column("left.pressure_Pa_abs");
  const auto& p_one = single.trace.column("left.pressure_Pa_abs");
  const auto& tank_one = single.trace.column("tank.supply_Pa_abs");
  ASSERT_EQ(p_two.size(), p_one.size());
  for (std::size_t i = 0; i < p_one.size(); i += 50) {
    EXPECT_NEAR(p_two[i], p_one[i], 1e-6 * p_one[i]) << "t = " << t[i];
    EXPECT_NEAR(supply[i], tank_one[i], 1e-6 * tank_one[i]) << "t = " << t[i];
  }
}

// ∂f/∂y of the shared-supply loop, assembled from each block's rows and the chain rule
// through the ports (the tank's row through both valves' flows, both corners' columns
// through the tank's pressure), against central differences of its right-hand side.
TEST(ClosedLoop, TheJacobianThroughThePortsMatchesDifferences) {
  SharedSupply two = corners_on_one_tank(2, 0.005);
  two.commands[0]->hold(1.5);
  two.commands[1]->hold(-0.7);  // the right corner vents: it draws nothing from the tank
  const sim::ClosedLoop& loop = *two.loop;
  const int n = loop.size();
  std::vector<double> y = loop.initial_state();
  y[0] = 0.01;
  y[1] = 0.2;
  y[2] = -0.003;
  y[4] = 5.5e5;
  y[5] = -0.004;
  y[9] = 4.1e5;
  y[10] = 8.7e5;
  ASSERT_TRUE(loop.has_jacobian());
  std::vector<double> f(static_cast<std::size_t>(n)), J(static_cast<std::size_t>(n * n));
  ASSERT_EQ(loop.rhs(0.0, y.data(), f.data()), 0);
  ASSERT_EQ(loop.jacobian(0.0, y.data(), f.data(), J.data()), 0);
  const std::vector<double> scale = {0.01, 0.1, 0.01, 0.1, 1e5, 0.01, 0.1, 0.01, 0.1, 1e5, 1e5};
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * scale[static_cast<std::size_t>(j)];
    std::vector<double> up = y, down = y, f_up(f.size()), f_down(f.size());
    up[static_cast<std::size_t>(j)] += h;
    down[static_cast<std::size_t>(j)] -= h;
    ASSERT_EQ(loop.rhs(0.0, up.data(), f_up.data()), 0);
    ASSERT_EQ(loop.rhs(0.0, down.data(), f_down.data()), 0);
    for (int i = 0; i < n; ++i) {
      const double difference =
          (f_up[static_cast<std::size_t>(i)] - f_down[static_cast<std::size_t>(i)]) / (2 * h);
      const double analytic = J[static_cast<std::size_t>(i + j * n)];
      EXPECT_NEAR(analytic, difference, 1e-5 * std::fabs(difference) + 1e-9)
          << "d f[" << loop.layout().slots()[static_cast<std::size_t>(i)].name << "] / d "
          << loop.layout().slots()[static_cast<std::size_t>(j)].name;
    }
  }
  // The tank's row has both corners' pressures only where their valve connects it.
  const int tank_row = loop.layout().slot_index("tank.supply_Pa_abs");
  EXPECT_NE(J[static_cast<std::size_t>(tank_row + loop.layout().slot_index("left.pressure_Pa_abs") * n)], 0.0);
  EXPECT_EQ(J[static_cast<std::size_t>(tank_row + loop.layout().slot_index("right.pressure_Pa_abs") * n)], 0.0);
}

class Reader final : public sim::Block {
 public:
  explicit Reader(const sim::Block* other) : other_(other) {}
  void declare(sim::StateLayout&) override {}
  std::vector<const sim::Block*> reads() const override { return {other_}; }
  const sim::Block* other_;
};

TEST(ClosedLoop, BlocksThatReadOneAnotherInACircleAreRefused) {
  auto a = std::make_unique<Reader>(nullptr);
  auto b = std::make_unique<Reader>(a.get());
  a->other_ = b.get();
  std::vector<std::unique_ptr<sim::Block>> parts;
  parts.push_back(std::move(a));
  parts.push_back(std::move(b));
  EXPECT_THROW(sim::ClosedLoop{std::move(parts)}, std::logic_error);
}

TEST(ClosedLoop, TwoSlotsOfOneNameAreRefused) {
  std::vector<std::unique_ptr<sim::Block>> parts;
  parts.push_back(std::make_unique<sim::blocks::PassiveCorner>(
      physics::PassivePlantParams{}, sim::blocks::SegmentInputs{}, sim::blocks::CornerSettings{}));
  parts.push_back(std::make_unique<sim::blocks::PassiveCorner>(
      physics::PassivePlantParams{}, sim::blocks::SegmentInputs{}, sim::blocks::CornerSettings{}));
  EXPECT_THROW(sim::ClosedLoop{std::move(parts)}, std::logic_error);
}

}  // namespace
}  // namespace airsusp
