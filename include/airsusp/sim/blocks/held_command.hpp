#pragma once
/// The command an ECU holds between its samples (zero-order hold), through the valve drive
/// (saturation, dead band) and, where modelled, the spool's second-order lag (SPEC §7).

#include "airsusp/physics/spool.hpp"
#include "airsusp/sim/blocks/sources.hpp"

namespace airsusp::sim::blocks {

struct HeldCommandSettings {
  std::string prefix;
  physics::SpoolParams drive;
  bool spool = false;  ///< integrate the spool: slots s [V] and s' [V/s]
  double spool_abs_tol_V = 1.0e-6;
  double spool_rate_abs_tol_V_s = 1.0e-3;
  /// What u_request_V is clamped to in the trace [V].
  double inversion_limit_V = 1000.0;
};

/// Port: the opening command at the orifice, the held command through saturation and dead
/// band, or the spool's clipped position (∂/∂s: 1 inside ±umax, 0 beyond).
class HeldCommand final : public CommandSource {
 public:
  explicit HeldCommand(HeldCommandSettings settings) : settings_(std::move(settings)) {}

  const physics::SpoolParams& drive() const { return settings_.drive; }
  double held_V() const { return held_V_; }
  /// Holds a new command from now on [V] (±inf: all the way); true when what reaches the
  /// valve through saturation and dead band changes, i.e. the right-hand side changes.
  bool hold(double command_V);

  void declare(StateLayout& layout) override;
  int outputs(double t, const double* y, Ports& ports, bool gradients) const override;
  int derivatives(double t, const double* y, const Ports& ports, double* ydot) const override;
  int jacobian(double t, const double* y, const Ports& ports, JacobianView J) const override;
  std::optional<RunEnd> signals(double t, const double* y, const Ports& ports,
                                double* out) const override;

 private:
  HeldCommandSettings settings_;
  double held_V_ = 0.0;
  int slot_ = -1;
  int signal_ = 0;
};

}  // namespace airsusp::sim::blocks
