#pragma once
// The command line's exit statuses and its one form of an error line.

#include <fmt/format.h>

#include <cstdio>
#include <string_view>

namespace airsusp::cli {

inline constexpr int kExitUnexpected = 1;  // a run ended other than expected, or output failed
inline constexpr int kExitBadInput = 2;    // bad command line or scenario

/// "airsusp: error: `what`" on standard error, as every command reports a failure.
inline void print_error(std::string_view what) { fmt::print(stderr, "airsusp: error: {}\n", what); }

}  // namespace airsusp::cli
