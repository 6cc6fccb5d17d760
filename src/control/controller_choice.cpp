#include "airsusp/control/controller_choice.hpp"

#include <stdexcept>

#include "airsusp/control/backstepping_ecu.hpp"

namespace airsusp::control {

const std::vector<std::string>& controller_type_names() {
  static const std::vector<std::string> names = {"backstepping", "limited_backstepping", "skyhook",
                                                 "lqr"};
  return names;
}

const char* to_string(ControllerType type) {
  switch (type) {
    case ControllerType::kBackstepping:
      return "backstepping";
    case ControllerType::kLimitedBackstepping:
      return "limited_backstepping";
    case ControllerType::kSkyhook:
      return "skyhook";
    case ControllerType::kLqr:
      return "lqr";
  }
  return "backstepping";
}

ControllerType controller_type_from(const std::string& name) {
  for (auto type : {ControllerType::kBackstepping, ControllerType::kLimitedBackstepping,
                    ControllerType::kSkyhook, ControllerType::kLqr}) {
    if (name == to_string(type)) return type;
  }
  throw std::invalid_argument("unknown controller '" + name + "'");
}

std::unique_ptr<Controller> make_controller(const ControllerChoice& choice,
                                            const DesignModel& design,
                                            const BacksteppingGains& gains,
                                            const RoadAdaptationParams& adaptation) {
  const physics::ActivePlantParams& model = design.plant;
  const double sample_rate_Hz = design.sample_rate_Hz;
  switch (choice.type) {
    case ControllerType::kBackstepping:
      return std::make_unique<BacksteppingEcu>(model, gains, adaptation);
    case ControllerType::kLimitedBackstepping:
      return std::make_unique<LimitedBacksteppingController>(model, choice.limited, sample_rate_Hz,
                                                             choice.levelling_time_s);
    case ControllerType::kSkyhook:
      return std::make_unique<SkyhookController>(model, choice.skyhook, choice.levelling_time_s);
    case ControllerType::kLqr:
      return std::make_unique<LqrController>(design, choice.lqr, choice.lqr_max_command_V,
                                             choice.levelling_time_s);
  }
  return std::make_unique<BacksteppingEcu>(model, gains, adaptation);
}

}  // namespace airsusp::control
