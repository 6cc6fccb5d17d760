#pragma once
/// Which sampled controller a run uses, with the parameters of each, as a plain value a
/// scenario file can fill and a simulator can copy.

#include <memory>
#include <string>
#include <vector>

#include "airsusp/control/backstepping.hpp"
#include "airsusp/control/controller.hpp"
#include "airsusp/control/design_model.hpp"
#include "airsusp/control/limited_backstepping.hpp"
#include "airsusp/control/lqr.hpp"
#include "airsusp/control/road_adaptation.hpp"
#include "airsusp/control/skyhook.hpp"

namespace airsusp::control {

enum class ControllerType { kBackstepping, kLimitedBackstepping, kSkyhook, kLqr };

/// "backstepping", "limited_backstepping", "skyhook", "lqr".
const char* to_string(ControllerType type);
/// The names above, in that order.
const std::vector<std::string>& controller_type_names();
/// Throws std::invalid_argument for an unknown name.
ControllerType controller_type_from(const std::string& name);

struct ControllerChoice {
  ControllerType type = ControllerType::kBackstepping;
  LimitedBacksteppingParams limited;
  SkyhookParams skyhook;
  LqrWeights lqr;
  double lqr_max_command_V = 5.0;  ///< the LQR clips its command to ±this [V]
  /// τ of the levelling by which the sampled laws (limited backstepping, skyhook, LQR) learn
  /// the static pressure instead of assuming the design's (static_pressure.hpp) [s].
  double levelling_time_s = 10.0;
};

/// Builds the controller from its design model (the car, spool and ECU it assumes; not the
/// plant it will run on). The thesis backstepping takes `gains` and `adaptation`; the others
/// take their own parameters. Throws std::invalid_argument (or std::runtime_error where a
/// design does not converge) naming the parameter at fault.
std::unique_ptr<Controller> make_controller(const ControllerChoice& choice,
                                            const DesignModel& design,
                                            const BacksteppingGains& gains,
                                            const RoadAdaptationParams& adaptation);

}  // namespace airsusp::control
