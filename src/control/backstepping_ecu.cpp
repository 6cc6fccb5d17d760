#include "airsusp/control/backstepping_ecu.hpp"

namespace airsusp::control {

ControllerEntry backstepping_entry() {
  ControllerEntry e;
  e.name = "backstepping";
  e.description = "the thesis' backstepping law with its road adaptation (chapter 4)";
  e.continuous_time = true;
  e.thesis_gains = true;
  e.bounded_command = false;
  e.make = [](const DesignModel& design, const ControllerChoice&, const BacksteppingGains& gains,
              const RoadAdaptationParams& adaptation) -> std::unique_ptr<Controller> {
    return std::make_unique<BacksteppingEcu>(design.plant, gains, adaptation);
  };
  return e;
}

}  // namespace airsusp::control
