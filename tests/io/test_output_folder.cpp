// OutputFolder: a command's output folder appears, or is replaced, as a whole at commit().
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include "io_test_util.hpp"
#include "ofnav/io/output_folder.hpp"

namespace fs = std::filesystem;
using ofnav::io::OutputFolder;

namespace {

using ofnav::io::test::readFile;
using ofnav::io::test::TempDir;

std::size_t count(const fs::path& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator{}));
}

}  // namespace

TEST(OutputFolder, NothingAppearsBeforeCommitAndAnAbandonedFolderLeavesNothing) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  {
    OutputFolder out(dir / "a" / "b", "test");
    out.write("x.txt", "1");
    out.write("sub/y.txt", "2");
    EXPECT_FALSE(fs::exists(dir / "a" / "b"));
  }
  EXPECT_EQ(count(dir), 0u);  // the staging folder and the parent "a" it made are gone
}

TEST(OutputFolder, CommitPutsEveryFileInPlaceWithTheMarker) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  OutputFolder out(dir / "o", "the provenance");
  out.write("x.txt", "1");
  out.write("sub/y.txt", "2");
  out.commit();
  EXPECT_EQ(readFile(dir / "o" / "x.txt"), "1");
  EXPECT_EQ(readFile(dir / "o" / "sub" / "y.txt"), "2");
  EXPECT_NE(readFile(dir / "o" / ofnav::io::kOutputMarker).find("the provenance"),
            std::string::npos);
  EXPECT_EQ(count(dir), 1u);  // no staging folder left
}

TEST(OutputFolder, ReplacesAnEarlierOutputAsAWhole) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  {
    OutputFolder first(dir / "o", "first");
    first.write("old.txt", "old");
    first.write("keep.txt", "v1");
    first.commit();
  }
  {
    OutputFolder second(dir / "o", "second");
    second.write("keep.txt", "v2");
    EXPECT_EQ(readFile(dir / "o" / "keep.txt"), "v1");  // until commit
    second.commit();
  }
  EXPECT_FALSE(fs::exists(dir / "o" / "old.txt"));
  EXPECT_EQ(readFile(dir / "o" / "keep.txt"), "v2");
  EXPECT_EQ(count(dir), 1u);
}

TEST(OutputFolder, RefusesAFileAndAFolderOfOtherFilesButTakesAnEmptyOne) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  { std::ofstream(dir / "file") << "x"; }
  fs::create_directories(dir / "theirs");
  { std::ofstream(dir / "theirs" / "notes.txt") << "x"; }
  fs::create_directories(dir / "empty");
  EXPECT_THROW(OutputFolder(dir / "file", "t"), std::invalid_argument);
  try {
    OutputFolder refused(dir / "theirs", "t");
    ADD_FAILURE() << "accepted a folder of other files";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "theirs").string()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'notes.txt'"), std::string::npos);
  }
  OutputFolder empty(dir / "empty", "t");
  empty.write("a.txt", "a");
  empty.commit();
  EXPECT_EQ(readFile(dir / "empty" / "a.txt"), "a");
  EXPECT_EQ(readFile(dir / "theirs" / "notes.txt"), "x");
}

TEST(OutputFolder, RefusesPathsThatLeaveTheFolder) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  OutputFolder out(dir / "o", "t");
  EXPECT_THROW(out.add("../x"), std::invalid_argument);
  EXPECT_THROW(out.add("/etc/x"), std::invalid_argument);
  EXPECT_THROW(out.add(""), std::invalid_argument);
}

TEST(OutputFolder, TheStagingFolderOfAKilledRunIsRemovedByTheNextOne) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  // A pid that no longer runs: a child that has exited and been reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  std::string h(host);
  for (char& c : h) {
    if (c == '/' || c == '.') c = '_';
  }
  const fs::path stale = dir / (".o.ofnav-staging-" + h + "-" + std::to_string(child));
  fs::create_directories(stale / "sub");
  { std::ofstream(stale / "sub" / "half.csv") << "run,"; }
  // A running process's staging folder (ours, under another name) is left alone.
  const fs::path live = dir / (".o.ofnav-staging-" + h + "-" + std::to_string(::getppid()));
  fs::create_directories(live);
  OutputFolder out(dir / "o", "t");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
}

// Exits 0 when a write past the file size limit fails naming the file and the reason, and
// leaves nothing in `dir`.
[[noreturn]] void writePastTheSizeLimit(const fs::path& dir) {
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max = 1024;
  ::setrlimit(RLIMIT_FSIZE, &limit);
  try {
    OutputFolder out(dir / "o", "t");
    out.write("runs.csv", std::string(4096, 'x'));
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    const bool named = what.find((dir / "o" / "runs.csv").string() +
                                 ": write failed: File too large") != std::string::npos;
    std::_Exit(named && !fs::exists(dir / "o") && count(dir) == 0 ? 0 : 1);
  }
  std::_Exit(2);
}

TEST(OutputFolder, AFailedWriteNamesTheDestinationFileAndTheReason) {
  // The process's file size limit stands in for a full disk: write() fails (EFBIG) past 1 KiB.
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  EXPECT_EXIT(writePastTheSizeLimit(dir), ::testing::ExitedWithCode(0), "");
}
