// The manifest of an output folder: a command's second run into a folder removes what the
// first wrote and the second did not, never a file no manifest lists.

#include "airsusp/io/output_folder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include "../support/scratch_dir.hpp"

namespace airsusp::io {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = airsusp::test::scratch_root() / ("airsusp_output_folder_" + name);
  fs::remove_all(dir);
  return dir;
}

/// One command's outputs: writes each file through an OutputFolder, then commits.
void command_writes(const fs::path& dir, const std::vector<std::string>& files) {
  OutputFolder folder(dir);
  for (const std::string& f : files) write(folder.file(f), "output " + f);
  folder.commit();
}

TEST(OutputFolder, ASecondCommandRemovesWhatTheFirstWroteAndItDidNot) {
  const fs::path dir = fresh_dir("second");
  command_writes(dir, {"a.csv", "summary.json", "figures/a.svg", "figures/b.svg"});
  EXPECT_EQ(slurp(dir / kOutputManifest),
            "# Files the last airsusp command wrote here; the next one writing here removes "
            "those it does not write again.\na.csv\nfigures/a.svg\nfigures/b.svg\nsummary.json\n");
  write(dir / "notes.txt", "mine");
  write(dir / "data" / "road.csv", "mine too");
  command_writes(dir, {"b.csv", "summary.json"});
  EXPECT_FALSE(fs::exists(dir / "a.csv"));
  EXPECT_FALSE(fs::exists(dir / "figures")) << "an emptied figures/ stays";
  EXPECT_EQ(slurp(dir / "b.csv"), "output b.csv");
  EXPECT_EQ(slurp(dir / "notes.txt"), "mine");
  EXPECT_EQ(slurp(dir / "data" / "road.csv"), "mine too");
  EXPECT_EQ(slurp(dir / kOutputManifest),
            "# Files the last airsusp command wrote here; the next one writing here removes "
            "those it does not write again.\nb.csv\nsummary.json\n");
}

TEST(OutputFolder, AFolderWithAUsersFileInItStays) {
  const fs::path dir = fresh_dir("user_figure");
  command_writes(dir, {"figures/a.svg"});
  write(dir / "figures" / "sketch.svg", "mine");
  command_writes(dir, {"summary.json"});
  EXPECT_FALSE(fs::exists(dir / "figures" / "a.svg"));
  EXPECT_EQ(slurp(dir / "figures" / "sketch.svg"), "mine");
}

TEST(OutputFolder, AFolderWithoutAManifestLosesNothing) {
  const fs::path dir = fresh_dir("no_manifest");
  write(dir / "old.csv", "from before manifests");
  command_writes(dir, {"new.csv"});
  EXPECT_EQ(slurp(dir / "old.csv"), "from before manifests");
}

TEST(OutputFolder, AManifestEditedByHandRemovesNothingOutsideItsFolder) {
  const fs::path root = fresh_dir("outside");
  const fs::path dir = root / "out";
  write(root / "precious.txt", "outside");
  write(dir / "sub" / "x.txt", "listed through a sub-folder");
  write(dir / kOutputManifest, "../precious.txt\n" + (root / "precious.txt").string() +
                                   "\nsub/../../precious.txt\n" + "sub\n\n# a comment\n");
  command_writes(dir, {"summary.json"});
  EXPECT_EQ(slurp(root / "precious.txt"), "outside");
  EXPECT_TRUE(fs::exists(dir / "sub" / "x.txt")) << "a folder is no file a manifest lists";
  EXPECT_EQ(manifest_paths("a.csv\r\n../b\n/c\n# d\n\nfigures/e.svg\n" +
                           std::string(kOutputManifest) + "\n"),
            (std::vector<std::string>{"a.csv", "figures/e.svg"}));
}

// A figures/ that the user replaced by a link to a folder of their own is not followed: the
// files in that folder, the old figures' names among them, stay, and so does the link.
TEST(OutputFolder, ALinkedFolderIsNotFollowed) {
  const fs::path dir = fresh_dir("linked");
  const fs::path mine = fresh_dir("linked_mine");
  command_writes(dir, {"a.csv", "figures/a.svg"});
  fs::create_directories(mine);
  fs::rename(dir / "figures" / "a.svg", mine / "a.svg");
  fs::remove(dir / "figures");
  fs::create_directory_symlink(mine, dir / "figures");
  command_writes(dir, {"a.csv"});
  EXPECT_EQ(slurp(mine / "a.svg"), "output figures/a.svg");
  EXPECT_TRUE(fs::is_symlink(dir / "figures"));
  fs::remove_all(mine);
}

TEST(OutputFolder, AFailedCommandLeavesTheOldManifest) {
  const fs::path dir = fresh_dir("failed");
  command_writes(dir, {"a.csv"});
  const std::string before = slurp(dir / kOutputManifest);
  {
    OutputFolder folder(dir);
    write(folder.file("b.csv"), "half");
    // No commit: the command failed.
  }
  EXPECT_EQ(slurp(dir / kOutputManifest), before);
  EXPECT_TRUE(fs::exists(dir / "a.csv"));
}

}  // namespace
}  // namespace airsusp::io
