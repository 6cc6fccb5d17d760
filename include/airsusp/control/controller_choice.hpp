#pragma once
/// Which sampled controller a run uses, with the parameters of each, as a plain value a
/// scenario file can fill and a simulator can copy. The controllers and their parameter
/// structs are the registry's (controller_registry.hpp).

#include <any>
#include <map>
#include <memory>
#include <string>

#include "airsusp/control/backstepping.hpp"
#include "airsusp/control/controller.hpp"
#include "airsusp/control/design_model.hpp"
#include "airsusp/control/road_adaptation.hpp"

namespace airsusp::control {

struct ControllerChoice {
  /// A name of the registry (controller_type_names()): "backstepping", "lqr", ...
  std::string type = "backstepping";
  /// τ of the levelling by which the sampled laws (levelling_controller_names()) learn the
  /// static pressure instead of assuming the design's (static_pressure.hpp) [s].
  double levelling_time_s = 10.0;

  /// The parameter struct of controller `name` (ControllerEntry::defaults until a value is
  /// set). Throws std::invalid_argument for an unknown name.
  const std::any& params_of(const std::string& name) const;
  /// The same, to set: a copy of the defaults from the first call on.
  std::any& params_of(const std::string& name);

  /// The parameter struct of controller `name` as its type P (std::bad_any_cast for another).
  template <class P>
  const P& params(const std::string& name) const {
    return std::any_cast<const P&>(params_of(name));
  }
  template <class P>
  P& params(const std::string& name) {
    return std::any_cast<P&>(params_of(name));
  }
  /// The parameter struct of the chosen controller (`type`).
  template <class P>
  const P& params() const {
    return params<P>(type);
  }

 private:
  /// The parameters set so far, by controller name.
  std::map<std::string, std::any> params_;
};

/// Builds the chosen controller (the registry entry of `choice.type`) from its design model
/// (the car, spool and ECU it assumes; not the plant it will run on). The thesis
/// backstepping takes `gains` and `adaptation`; the others take their own parameters. Throws
/// std::invalid_argument for an unknown type, or (std::runtime_error where a design does
/// not converge) naming the parameter at fault.
std::unique_ptr<Controller> make_controller(const ControllerChoice& choice,
                                            const DesignModel& design,
                                            const BacksteppingGains& gains,
                                            const RoadAdaptationParams& adaptation);

}  // namespace airsusp::control
