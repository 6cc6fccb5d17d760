#pragma once
/// The thesis' backstepping law with its road adaptation as a sampled controller: the
/// filter advances exactly over each sample, the road adaptation runs in discrete time,
/// and the command (not limited: the law asks what it asks) is held until the next sample.

#include "airsusp/control/backstepping.hpp"
#include "airsusp/control/controller.hpp"
#include "airsusp/control/controller_registry.hpp"
#include "airsusp/control/road_adaptation.hpp"

namespace airsusp::control {

class BacksteppingEcu final : public Controller {
 public:
  BacksteppingEcu(const physics::ActivePlantParams& model, const BacksteppingGains& gains,
                  const RoadAdaptationParams& adaptation)
      : law_(model, gains), adaptation_(adaptation) {}

  std::string name() const override { return "backstepping"; }
  void reset() override {
    law_.reset();
    adaptation_.reset();
  }
  ControlDecision step(const Measurement& measured, double dt_s) override {
    const double travel = measured.x[physics::kBodyPosition] - measured.x[physics::kWheelPosition];
    adaptation_.update(travel, measured.t_s);
    if (!std::isnan(measured.supply_pressure_Pa)) {
      law_.set_supply_pressure_Pa(measured.supply_pressure_Pa);
    }
    const BacksteppingOutput out = law_.step(measured.x, dt_s, adaptation_.band());
    ControlDecision d;
    d.command_V = out.command_V;
    d.desired_mass_flow_kg_s = out.mass_flow_demand_kg_s;
    d.road_mode = static_cast<int>(adaptation_.mode());
    d.comfort_band_m1_m = adaptation_.band().m1_m;
    d.comfort_band_m2_m = adaptation_.band().m2_m;
    d.filter_m = law_.filter_m();
    filter_m_ = law_.filter_m();
    feasible_ = out.feasible;
    return d;
  }

  /// The filter state x̄3 [m].
  int state_size() const override { return 1; }
  void get_state(double* out) const override { out[0] = law_.filter_m(); }
  void set_state(const double* in) override { law_.reset(in[0]); }
  void state_scales(double* out) const override { out[0] = 1e-2; }

  /// The filter state x̄3 after the last step [m], and whether the last command was feasible.
  double filter_m() const { return filter_m_; }
  bool feasible() const { return feasible_; }
  const RoadAdaptation& adaptation() const { return adaptation_; }

 private:
  BacksteppingController law_;
  RoadAdaptation adaptation_;
  double filter_m_ = 0.0;
  bool feasible_ = true;
};

/// The registry's entry of `controller.type: backstepping` (controller_registry.hpp): the
/// only law that also runs in continuous time, designed from the thesis gains.
ControllerEntry backstepping_entry();

}  // namespace airsusp::control
