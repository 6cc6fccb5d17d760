#pragma once
/// Suggestions in messages: the option a mistyped word most likely meant ("did you mean"),
/// and lists of options as messages and comments write them.

#include <optional>
#include <string>
#include <vector>

namespace airsusp::io::scenario_detail {

/// The closest of `options` to `word`, if it is close enough to be a likely typo.
std::optional<std::string> closest(const std::string& word,
                                   const std::vector<std::string>& options);

/// The items with `sep` between them: "a, b, c".
std::string join(const std::vector<std::string>& items, const std::string& sep = ", ");

}  // namespace airsusp::io::scenario_detail
