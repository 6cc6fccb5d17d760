// Tests of reading measured profiles and force tables from CSV: the format, and every error
// naming the file, the line, the column and the value.

#include "airsusp/io/profile_csv.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>
#include "../support/scratch_dir.hpp"

namespace airsusp::io {
namespace {

namespace fs = std::filesystem;

/// A fresh folder per test under the system's temporary folder (a random suffix keeps
/// parallel runs apart), removed afterwards.
class ProfileCsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = airsusp::test::scratch_root() / ("airsusp_profile_csv_" + std::string(info->name()) +
                                           "_" + std::to_string(std::random_device{}()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path path = folder_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  /// The message of the std::runtime_error read_profile_csv throws (fails if none).
  static std::string error_of(const fs::path& path, const std::string& x = "t_s",
                              const std::string& y = "height_m") {
    try {
      read_profile_csv(path, x, y);
    } catch (const std::runtime_error& error) {
      return error.what();
    }
    ADD_FAILURE() << "no std::runtime_error for " << path;
    return {};
  }

  fs::path folder_;
};

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "message: " << (text)

TEST_F(ProfileCsvTest, ReadsTheTwoNamedColumnsSkippingCommentsAndBlankLines) {
  const fs::path path = write("road.csv",
                              "# measured on the test track\n"
                              "# speed 20 m/s\n"
                              "\n"
                              "t_s, note ,height_m\r\n"
                              "0.0,start,-1.5e-3\r\n"
                              "  # a comment between rows\n"
                              "0.1,, 0.002\n"
                              "0.25,x,5E-3\n"
                              "\n"
                              "0.3,y,+0.01\n");
  const ProfileTable table = read_profile_csv(path, "t_s", "height_m");
  EXPECT_EQ(table.x, (std::vector<double>{0.0, 0.1, 0.25, 0.3}));
  EXPECT_EQ(table.y, (std::vector<double>{-1.5e-3, 0.002, 5e-3, 0.01}));
  // Columns in any order; a force table is read the same way.
  const ProfileTable swapped = read_profile_csv(path, "height_m", "t_s");
  EXPECT_EQ(swapped.y, table.x);
}

TEST_F(ProfileCsvTest, MissingFileIsNamed) {
  const fs::path path = folder_ / "absent.csv";
  const std::string message = error_of(path);
  EXPECT_CONTAINS(message, path.string() + ": cannot open");
  EXPECT_CONTAINS(message, "no such file");
  const std::string folder_message = error_of(folder_);
  EXPECT_CONTAINS(folder_message, "not a regular file");
}

TEST_F(ProfileCsvTest, EmptyOrCommentOnlyFileHasNoHeader) {
  const fs::path path = write("empty.csv", "# nothing\n\n");
  EXPECT_CONTAINS(error_of(path), path.string() + ": no header line");
}

TEST_F(ProfileCsvTest, MissingColumnListsTheColumnsPresent) {
  const fs::path path = write("cols.csv", "# c\ntime_s,z_m\n0,0\n1,1\n");
  const std::string message = error_of(path);
  EXPECT_CONTAINS(message, path.string() + ":2: column 't_s' not found");
  EXPECT_CONTAINS(message, "columns present: time_s, z_m");
  const std::string message_y = error_of(path, "time_s", "height_m");
  EXPECT_CONTAINS(message_y, ":2: column 'height_m' not found");
  const fs::path twice = write("twice.csv", "t_s,height_m,t_s\n0,0,0\n1,1,1\n");
  EXPECT_CONTAINS(error_of(twice), ":1: column 't_s' appears twice (columns 1 and 3)");
}

TEST_F(ProfileCsvTest, CellThatIsNotANumberNamesLineColumnAndValue) {
  const fs::path path = write("text.csv", "t_s,height_m\n0,0\n0.1,0.002\n0.2,abc\n");
  EXPECT_CONTAINS(error_of(path), path.string() + ":4: column 'height_m': 'abc' is not a number");
  const fs::path partial = write("partial.csv", "t_s,height_m\n0,0\n0.1x,0.002\n");
  EXPECT_CONTAINS(error_of(partial), partial.string() + ":3: column 't_s': '0.1x' is not a number");
  const fs::path empty_cell = write("empty_cell.csv", "t_s,height_m\n0,0\n0.1,\n");
  EXPECT_CONTAINS(error_of(empty_cell), ":3: column 'height_m': empty cell");
}

TEST_F(ProfileCsvTest, NonFiniteValuesAreRejected) {
  const fs::path nan = write("nan.csv", "t_s,height_m\n0,0\n0.1,nan\n");
  EXPECT_CONTAINS(error_of(nan), nan.string() + ":3: column 'height_m': 'nan' is not finite");
  const fs::path inf = write("inf.csv", "t_s,height_m\n0,0\ninf,0\n");
  EXPECT_CONTAINS(error_of(inf), inf.string() + ":3: column 't_s': 'inf' is not finite");
  const fs::path huge = write("huge.csv", "t_s,height_m\n0,0\n1,1e999\n");
  EXPECT_CONTAINS(error_of(huge), ":3: column 'height_m': '1e999' is out of the range");
}

TEST_F(ProfileCsvTest, XMustBeStrictlyIncreasing) {
  const fs::path path = write("order.csv",
                              "# header comment\n"
                              "# another\n"
                              "t_s,height_m\n"
                              "0.0,0\n"
                              "0.1,0\n"
                              "0.2,0\n"
                              "0.2,0.01\n");
  EXPECT_CONTAINS(error_of(path),
                  path.string() + ":7: t_s 0.2 at line 7 is not after 0.2 at line 6");
  const fs::path back = write("back.csv", "t_s,height_m\n0.0,0\n0.5,0\n\n0.3,0\n");
  EXPECT_CONTAINS(error_of(back),
                  back.string() + ":5: t_s 0.3 at line 5 is not after 0.5 at line 3");
}

TEST_F(ProfileCsvTest, RowsMustHaveAsManyCellsAsTheHeader) {
  const fs::path path = write("short.csv", "t_s,note,height_m\n0,a,0\n1,b\n");
  EXPECT_CONTAINS(error_of(path), path.string() + ":3: 2 cells, but the header (line 1) names 3");
}

TEST_F(ProfileCsvTest, FewerThanTwoRowsIsAnError) {
  const fs::path one = write("one.csv", "t_s,height_m\n0,0\n");
  EXPECT_CONTAINS(error_of(one), one.string() + ":2: 1 data row(s) of 't_s' and 'height_m'");
  EXPECT_CONTAINS(error_of(one), "at least 2");
  const fs::path none = write("none.csv", "t_s,height_m\n# no data\n");
  EXPECT_CONTAINS(error_of(none), "0 data row(s)");
}

}  // namespace
}  // namespace airsusp::io
