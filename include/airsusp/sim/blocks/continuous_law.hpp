#pragma once
/// The thesis' backstepping law run in continuous time, as the thesis ran it (SPEC §2): its
/// road filter x̄3 a state of the loop, its road adaptation driven by located threshold
/// crossings and dwell deadlines, its command through the valve drive (saturation, dead
/// band; none in the thesis preset) straight to the valve.

#include "airsusp/control/backstepping.hpp"
#include "airsusp/control/road_adaptation.hpp"
#include "airsusp/physics/spool.hpp"
#include "airsusp/sim/blocks/corner.hpp"
#include "airsusp/sim/blocks/sources.hpp"

namespace airsusp::sim::blocks {

struct ContinuousLawSettings {
  std::string prefix;
  double filter_abs_tol_m = 1.0e-10;
  physics::SpoolParams drive;  ///< saturation and dead band of the command
  /// |u| at which the valve inversion counts as singular (ends the run when unlimited) [V].
  double inversion_limit_V = 1000.0;
};

/// Slot x̄3 [m]; ports: the valve command and the law's request; roots: the road
/// adaptation's threshold and, with no saturation, the inversion's limit.
class ContinuousLaw final : public CommandSource {
 public:
  /// `design` is the model the law is designed from (not necessarily the plant's).
  ContinuousLaw(const physics::ActivePlantParams& design, const control::BacksteppingGains& gains,
                const control::RoadAdaptationParams& adaptation, ContinuousLawSettings settings);
  /// The corner it controls and the reservoir it inverts its valve at (none: the design's Ps).
  void connect(const ActiveCorner& corner, const SupplySource* supply);

  const control::RoadAdaptation& adaptation() const { return adaptation_; }
  /// The law at state y, its valve inverted at the supply pressure of y.
  control::BacksteppingOutput law_at(const double* y) const;

  void declare(StateLayout& layout) override;
  std::vector<const Block*> reads() const override;
  int outputs(double t, const double* y, Ports& ports, bool gradients) const override;
  int derivatives(double t, const double* y, const Ports& ports, double* ydot) const override;
  /// Its command depends on the state through the law and its own derivatives: left to
  /// difference quotients (docs/model.md, "Speed").
  bool has_jacobian() const override { return false; }
  void roots(double t, const double* y, const Ports& ports, double* g) const override;
  void root_directions(int* directions) const override;
  EventResponse on_roots(double t, const double* y, const int* info, EventSink& events) override;
  double next_deadline_s() const override { return adaptation_.deadline_s(); }
  void on_deadline(double t, const double* y, EventSink& events) override;
  std::optional<RunEnd> signals(double t, const double* y, const Ports& ports,
                                double* out) const override;

  /// Why the run ends where the law has no command: the flow it asks for and the pressures
  /// the valve has to give it.
  std::string inversion_reason(double t, const double* y) const;

 private:
  /// The law's command through the valve drive; NaN where it has none and nothing limits it.
  double driven_command(const control::BacksteppingOutput& law) const;

  control::BacksteppingController law_;
  control::RoadAdaptation adaptation_;
  ContinuousLawSettings settings_;
  const ActiveCorner* corner_ = nullptr;
  const SupplySource* supply_ = nullptr;
  int slot_ = 0;
  int root_ = 0;
  int signal_ = 0;
  int filter_rate_port_ = -1;
  int request_port_ = -1;
  int demand_port_ = -1;
};

}  // namespace airsusp::sim::blocks
