#pragma once
/// The controllers a command is asked to run (`--controllers a,b` and the Python lists),
/// checked the same way by every command against the one registry.

#include <string>
#include <vector>

namespace airsusp::io {

/// Whether a list may name the passive car: where it is always run anyway (compare,
/// frequency) it may, and is dropped; where it is the reference (robustness, valve sizing),
/// it may not.
enum class PassiveInList { kDropped, kRefused };

/// `names` checked: each a controller.type of the registry (or "passive" where allowed), none
/// empty, none twice; "passive" dropped where allowed. Throws std::invalid_argument naming
/// `option`, the value, the accepted names and the closest one ("did you mean 'lqr'?").
/// An empty `names` is returned as it is (the command's own default).
std::vector<std::string> checked_controllers(const std::vector<std::string>& names,
                                             PassiveInList passive,
                                             const std::string& option = "--controllers");

/// A comma-separated list split as written ("lqr,,skyhook" has an empty name, which
/// checked_controllers refuses); an empty text is an empty list.
std::vector<std::string> split_controller_list(const std::string& text);

}  // namespace airsusp::io
