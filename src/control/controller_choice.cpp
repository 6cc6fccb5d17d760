#include "airsusp/control/controller_choice.hpp"

#include "airsusp/control/controller_registry.hpp"

namespace airsusp::control {

const std::any& ControllerChoice::params_of(const std::string& name) const {
  const auto set = params_.find(name);
  if (set != params_.end()) return set->second;
  return controller_entry(name).defaults;
}

std::any& ControllerChoice::params_of(const std::string& name) {
  const auto set = params_.find(name);
  if (set != params_.end()) return set->second;
  return params_.emplace(name, controller_entry(name).defaults).first->second;
}

std::unique_ptr<Controller> make_controller(const ControllerChoice& choice,
                                            const DesignModel& design,
                                            const BacksteppingGains& gains,
                                            const RoadAdaptationParams& adaptation) {
  return controller_entry(choice.type).make(design, choice, gains, adaptation);
}

}  // namespace airsusp::control
