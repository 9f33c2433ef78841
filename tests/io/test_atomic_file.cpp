// All-or-nothing output and error messages of the io module's shared pieces.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ofnav/io/atomic_file.hpp"
#include "ofnav/io/format_error.hpp"

namespace fs = std::filesystem;
using ofnav::io::AtomicOutputGroup;

namespace {

fs::path scratchDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ofnav_atomic_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(FormatError, MessageNamesFileLocationAndProblem) {
  const ofnav::io::FormatError e("maps/a.yaml", "field 'resolution'", "must be > 0, got -1");
  EXPECT_STREQ(e.what(), "maps/a.yaml: field 'resolution': must be > 0, got -1");
  EXPECT_EQ(e.file(), fs::path("maps/a.yaml"));
  EXPECT_EQ(e.location(), "field 'resolution'");
}

TEST(AtomicOutputGroup, CommitMovesEveryFileIntoPlace) {
  const fs::path dir = scratchDir("commit");
  {
    AtomicOutputGroup group;
    group.write(dir / "a.txt", "alpha");
    group.write(dir / "b.txt", "beta");
    EXPECT_FALSE(fs::exists(dir / "a.txt"));  // nothing visible before commit
    group.commit();
  }
  EXPECT_EQ(readAll(dir / "a.txt"), "alpha");
  EXPECT_EQ(readAll(dir / "b.txt"), "beta");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 2);
}

TEST(AtomicOutputGroup, AbandonedGroupLeavesNothingBehind) {
  const fs::path dir = scratchDir("abandon");
  {
    AtomicOutputGroup group;
    group.write(dir / "a.txt", "alpha");
  }  // no commit: e.g. an exception unwound past it
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(AtomicOutputGroup, MissingFolderIsAnErrorNamingTheFile) {
  const fs::path dir = scratchDir("missing");
  AtomicOutputGroup group;
  try {
    group.write(dir / "no_such_folder" / "x.pgm", "data");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.pgm"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(AtomicOutputGroup, CreatedFoldersAreRemovedWithAnAbandonedGroupAndKeptOnCommit) {
  const fs::path dir = scratchDir("folders");
  {
    AtomicOutputGroup group;
    group.createFolder(dir / "out" / "s1");
    group.write(dir / "out" / "s1" / "table.md", "t");
  }  // abandoned: the file and both new folders go
  EXPECT_TRUE(fs::is_empty(dir));

  fs::create_directory(dir / "out");  // an existing folder is the caller's: it stays
  {
    AtomicOutputGroup group;
    group.createFolder(dir / "out" / "s1");
  }
  EXPECT_TRUE(fs::is_directory(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out" / "s1"));

  {
    AtomicOutputGroup group;
    group.createFolder(dir / "out" / "s2");
    group.write(dir / "out" / "s2" / "table.md", "t");
    group.commit();
  }
  EXPECT_EQ(readAll(dir / "out" / "s2" / "table.md"), "t");
}

TEST(AtomicOutputGroup, CreateFolderOverAFileIsAnErrorNamingIt) {
  const fs::path dir = scratchDir("folder_file");
  { std::ofstream(dir / "file") << "x"; }
  AtomicOutputGroup group;
  try {
    group.createFolder(dir / "file" / "s1");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("file"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readAll(dir / "file"), "x");
}
