#pragma once
/// Measured road profiles and force tables read from CSV (the file boundary).

#include <filesystem>
#include <string>
#include <vector>

namespace airsusp::io {

/// Two columns of a CSV file: x strictly increasing, y, same size ≥ 2, all finite. Units are
/// those of the columns read (name the columns with their units, e.g. "t_s", "height_m").
struct ProfileTable {
  std::vector<double> x;
  std::vector<double> y;
};

/// Reads columns `x_column` and `y_column` of a CSV file.
///
/// Format: lines starting with '#' (after optional blanks) and blank lines are ignored; the
/// first other line is the header, comma-separated column names (blanks around a name are
/// trimmed); every following line is a row with as many comma-separated cells as the header.
/// No quoting. Only the two requested columns are parsed, so the others may hold anything.
/// Lines may end in "\r\n".
///
/// Throws std::runtime_error with a message "FILE:LINE: ..." (just "FILE: ..." where no line
/// applies) naming the column and the offending value for: a file that is missing or cannot
/// be read, no header, a requested column missing (the message lists the columns present) or
/// named twice, a row with the wrong number of cells, a cell that is not a number, a
/// non-finite value, x not strictly increasing ("t_s 0.2 at line 7 is not after 0.2 at
/// line 6"), fewer than 2 rows.
ProfileTable read_profile_csv(const std::filesystem::path& path, const std::string& x_column,
                              const std::string& y_column);

}  // namespace airsusp::io
