#pragma once
/// The corners of a loop: the thesis' active quarter car (air spring, valve, bump stops,
/// unilateral tyre; SPEC §1) and the passive reference, each a block with its road and body
/// force as inputs.

#include <memory>
#include <optional>
#include <string>

#include "airsusp/physics/body_force.hpp"
#include "airsusp/physics/quarter_car.hpp"
#include "airsusp/physics/road.hpp"
#include "airsusp/sim/blocks/sources.hpp"

namespace airsusp::sim::blocks {

/// Absolute tolerances of a corner's slots.
struct CornerTolerances {
  double position_m = 1.0e-10;
  double velocity_m_s = 1.0e-9;
  double pressure_Pa = 1.0e-4;
};

/// The road and body force a corner sees within one integration segment. A road or force
/// that jumps at a breakpoint takes, inside the segment that ends there, its value from
/// just before the jump, and from the jump on in the next segment.
struct SegmentInputs {
  std::shared_ptr<const physics::Road> road = std::make_shared<physics::FlatRoad>();
  physics::BodyForce force;
  double segment_start_s = 0.0;
  double segment_end_s = HUGE_VAL;

  physics::PlantInputs at(double t) const;
  double road_at(double t) const;
};

/// Settings of a corner besides its plant.
struct CornerSettings {
  std::string prefix;          ///< put before its slot and signal names ("" in a quarter car)
  CornerTolerances tolerances;
  double track_width_m = 1.5;  ///< T_track of the roll angle [5.1]
  /// The spring counts as collapsed below this fraction of V0 (ends the run).
  double min_volume_fraction = 0.01;
};

/// Whether a corner's tyre is on the road (static equilibrium at the start), its changes
/// reported as events.
class TyreContact {
 public:
  /// A lift-off (false) or a touch-down (true) at t; nothing when the contact is as it was.
  void set(double t, bool in_contact, EventSink& events);
  /// At a restart: the change a jump of the road brings about (a step down the wheel cannot
  /// follow). A contact force of exactly zero leaves the contact as it was.
  void follow(double t, double contact_margin_N, EventSink& events) {
    if (contact_margin_N != 0.0) set(t, contact_margin_N > 0.0, events);
  }

 private:
  bool in_contact_ = true;
};

/// The active corner: slots x1, x2, x3, x4 [m, m/s] and P [Pa]; reads its valve's command
/// and, with a reservoir, the supply pressure, and gives the reservoir the flow it draws.
/// Roots: P at the bounds of its working range, the spring's collapse, P = 0, the tyre's
/// contact force (lift-off and touch-down).
class ActiveCorner final : public Block {
 public:
  ActiveCorner(const physics::ActivePlantParams& plant, SegmentInputs inputs,
               CornerSettings settings);
  /// Wires the valve's command (required) and a reservoir (optional); before the loop is built.
  void connect(const CommandSource& command, SupplySource* supply);

  const physics::ActivePlant& plant() const { return plant_; }
  /// Its first slot (x1; x2 .. P follow).
  int first_slot() const { return slot_; }
  physics::ActiveState state(const double* y) const {
    return {y[slot_], y[slot_ + 1], y[slot_ + 2], y[slot_ + 3], y[slot_ + 4]};
  }
  double travel_m(const double* y) const { return y[slot_] - y[slot_ + 2]; }
  /// The supply pressure at state y: the reservoir's, or NaN (the valve's own Ps).
  double supply_pressure_Pa(const double* y) const;

  void declare(StateLayout& layout) override;
  std::vector<const Block*> reads() const override;
  void initial_state(double* y) const override;
  void on_start(double t, const double* y, EventSink& events) override;
  int outputs(double t, const double* y, Ports& ports, bool gradients) const override;
  int derivatives(double t, const double* y, const Ports& ports, double* ydot) const override;
  int jacobian(double t, const double* y, const Ports& ports, JacobianView J) const override;
  void roots(double t, const double* y, const Ports& ports, double* g) const override;
  void root_directions(int* directions) const override;
  EventResponse on_roots(double t, const double* y, const int* info, EventSink& events) override;
  void on_restart(double t, const double* y, EventSink& events) override;
  void set_segment_end(double t_stop) override { inputs_.segment_end_s = t_stop; }
  void breakpoints(std::vector<double>& times) const override;
  std::optional<RunEnd> signals(double t, const double* y, const Ports& ports,
                                double* out) const override;
  std::string describe_state(const double* y) const override;

 private:
  physics::PlantInputs inputs_at(double t, const Ports& ports) const;

  physics::ActivePlant plant_;
  SegmentInputs inputs_;
  CornerSettings settings_;
  double min_volume_m3_;
  const CommandSource* command_ = nullptr;
  SupplySource* supply_ = nullptr;
  int slot_ = 0;
  int root_ = 0;
  int signal_ = 0;
  int drawn_port_ = -1;
  TyreContact contact_;
};

/// The passive reference corner: slots x1, x2, x3, x4; root: the tyre's contact force.
class PassiveCorner final : public Block {
 public:
  PassiveCorner(const physics::PassivePlantParams& plant, SegmentInputs inputs,
                CornerSettings settings);

  const physics::PassivePlant& plant() const { return plant_; }

  void declare(StateLayout& layout) override;
  int derivatives(double t, const double* y, const Ports& ports, double* ydot) const override;
  int jacobian(double t, const double* y, const Ports& ports, JacobianView J) const override;
  void roots(double t, const double* y, const Ports& ports, double* g) const override;
  EventResponse on_roots(double t, const double* y, const int* info, EventSink& events) override;
  void on_restart(double t, const double* y, EventSink& events) override;
  void set_segment_end(double t_stop) override { inputs_.segment_end_s = t_stop; }
  void breakpoints(std::vector<double>& times) const override;
  std::optional<RunEnd> signals(double t, const double* y, const Ports& ports,
                                double* out) const override;
  std::string describe_state(const double* y) const override;

 private:
  physics::PassiveState state(const double* y) const {
    return {y[slot_], y[slot_ + 1], y[slot_ + 2], y[slot_ + 3]};
  }

  physics::PassivePlant plant_;
  SegmentInputs inputs_;
  CornerSettings settings_;
  int slot_ = 0;
  int root_ = 0;
  int signal_ = 0;
  TyreContact contact_;
};

/// Roll angle from a corner's heave [5.1]: atan(2 x1 / T_track) [deg].
double roll_deg(double body_m, double track_m);

/// The signals of a corner, in order, with `prefix` before each name.
std::vector<SignalInfo> corner_signals(const std::string& prefix, bool active);

}  // namespace airsusp::sim::blocks
