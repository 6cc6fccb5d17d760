#pragma once
/// Numbers as text at the file and command-line boundary: written in their shortest
/// round-trip form, read back strictly (the whole text a plain decimal number).

#include <optional>
#include <string>

namespace airsusp::io {

/// Whether a text may name an infinity: a scenario's bound ("inf", ".inf") may, a swept
/// value or a table's cell may not.
enum class Infinity { kRejected, kAccepted };

/// The number the whole of `text` is: a finite decimal (leading blanks allowed, as strtod
/// reads them), or with Infinity::kAccepted also +infinity spelled inf, .inf, +inf or +.inf.
/// Nothing for anything else: empty text, trailing characters, hexadecimal, nan, "infinity",
/// a value that overflows a double.
std::optional<double> parse_number(const std::string& text, Infinity infinity);

/// The shortest text that reads back as the same double ("inf" and "-inf" for infinities).
std::string number_text(double value);

}  // namespace airsusp::io
