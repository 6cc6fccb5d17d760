#pragma once
/// The ECU that runs a sampled controller (SPEC §7): at each sample it measures the corner
/// (as late and as noisy as set), runs the controller and holds its command until the next.

#include <memory>
#include <random>
#include <vector>

#include "airsusp/control/controller.hpp"
#include "airsusp/sim/blocks/corner.hpp"
#include "airsusp/sim/blocks/held_command.hpp"

namespace airsusp::sim::blocks {

struct EcuBlockSettings {
  std::string prefix;
  double sample_rate_Hz = 1000.0;
  int delay_samples = 0;            ///< the controller sees the state this many samples late
  double noise_position_m = 0.0;    ///< standard deviation on x1, x3
  double noise_velocity_m_s = 0.0;  ///< standard deviation on x2, x4
  double noise_pressure_Pa = 0.0;   ///< standard deviation on P
  std::uint64_t noise_seed = 1;     ///< same seed, same noise
  /// Without valve saturation, a command of at least this magnitude ends the run [V].
  double inversion_limit_V = 1000.0;
};

/// No slots; discrete in time. Signals: the law's filter, road mode and comfort band, where
/// the controller has them (0 otherwise).
class EcuBlock final : public Block {
 public:
  EcuBlock(std::unique_ptr<control::Controller> controller, EcuBlockSettings settings);
  /// The corner it measures, the command it holds, the reservoir whose pressure it reads.
  void connect(const ActiveCorner& corner, HeldCommand& command, const SupplySource* supply);

  const control::Controller& controller() const { return *controller_; }

  void declare(StateLayout& layout) override;
  void on_start(double t, const double* y, EventSink& events) override;
  double sample_rate_Hz() const override { return settings_.sample_rate_Hz; }
  EventResponse on_sample_time(double t, const double* y, EventSink& events) override;
  std::optional<RunEnd> signals(double t, const double* y, const Ports& ports,
                                double* out) const override;

 private:
  /// A standard normal deviate, the same on every platform.
  double gaussian();

  std::unique_ptr<control::Controller> controller_;
  EcuBlockSettings settings_;
  const ActiveCorner* corner_ = nullptr;
  HeldCommand* command_ = nullptr;
  const SupplySource* supply_ = nullptr;
  double period_s_;
  std::vector<physics::ActiveState> delayed_;  ///< the last delay_samples + 1 true states
  std::size_t delay_head_ = 0;
  std::mt19937_64 noise_;
  control::ControlDecision last_decision_;
  int signal_ = 0;
};

}  // namespace airsusp::sim::blocks
