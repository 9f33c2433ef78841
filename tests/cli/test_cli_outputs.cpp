// Crash-safe outputs: an eval or compare that is interrupted, killed or fails to write leaves the
// previous complete output folder or none, never a mix and never a half-written file.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "cli_test_support.hpp"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

/// Starts ofnav with `args`, stdout and stderr to `log`, with SIGINT and SIGTERM at their
/// default actions (a test runner may start us with them ignored, and ignoring is inherited).
pid_t spawnOfnav(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all{OFNAV_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &files, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  return rc == 0 ? pid : -1;
}

int waitStatus(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

struct Stopped {
  int status = 0;
  double seconds = 0.0;  ///< from the signal to the exit
};

/// Starts `ofnav args` and sends it `sig` once it runs. A signal that lands while the program
/// is still being loaded (before main; libtorch takes a while on a loaded machine) takes the
/// default action, so such an attempt is repeated with a longer wait.
Stopped signalWhileRunning(const std::vector<std::string>& args, const fs::path& log, int sig) {
  for (int wait_ms = 800;; wait_ms *= 2) {
    const pid_t pid = spawnOfnav(args, log);
    if (pid <= 0) return {-1, 0.0};
    std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
    const auto t0 = Clock::now();
    ::kill(pid, sig);
    Stopped s;
    s.status = waitStatus(pid);
    s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!(WIFSIGNALED(s.status) && WTERMSIG(s.status) == sig) || wait_ms >= 12800) return s;
  }
}

/// Every file under `dir` (relative path -> bytes), hidden ones included.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = readFile(e.path());
  }
  return files;
}

/// Names in `dir` other than the test's own logs.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() < 4 || n.substr(n.size() - 4) != ".log") names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// The runs of a complete `ofnav eval --out` folder: summary.json parses, and runs.csv has its
/// header plus one row per run and configuration, each row complete.
std::size_t completeEvalRuns(const fs::path& dir) {
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir / "summary.json"));
  const std::size_t runs = summary.at("runs").get<std::size_t>();
  const std::size_t configs = summary.at("configs").size();
  std::istringstream csv(readFile(dir / "runs.csv"));
  std::string line, header;
  std::getline(csv, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << dir << " row " << rows;
    ++rows;
  }
  EXPECT_EQ(rows, runs * configs) << dir;
  EXPECT_FALSE(readFile(dir / "table.md").empty()) << dir;
  EXPECT_FALSE(readFile(dir / "timings.csv").empty()) << dir;
  EXPECT_TRUE(fs::exists(dir / ".ofnav-output")) << dir;
  return runs;
}

/// `ofnav eval` of S3 into `out`, as CliTest::run takes it.
std::string evalLine(std::size_t runs, const fs::path& out) {
  return "eval --scenario " + source("scenarios/s3.yaml") + " --runs " + std::to_string(runs) +
         " --seed 3 --quiet --out " + out.string();
}

std::vector<std::string> evalArgs(std::size_t runs, const fs::path& out) {
  return {"eval",
          "--scenario",
          source("scenarios/s3.yaml"),
          "--runs",
          std::to_string(runs),
          "--seed",
          "3",
          "--out",
          out.string(),
          "--quiet"};
}

}  // namespace

TEST_F(CliTest, SigintStopsAnEvalWithinASecondWithStatus130AndThePreviousOutputKept) {
  const fs::path out = dir_ / "eval";
  ASSERT_EQ(run(evalLine(2, out)).code, 0);
  const auto before = snapshot(out);
  // 3000 runs x 3 configurations take about a minute on the 2-core machine.
  const Stopped s = signalWhileRunning(evalArgs(3000, out), dir_ / "eval.log", SIGINT);
  ASSERT_TRUE(WIFEXITED(s.status)) << readFile(dir_ / "eval.log");
  EXPECT_EQ(WEXITSTATUS(s.status), 130);
  // Each running episode checks the stop at every control step (measured: under 0.1 s); the
  // bound is loose for a loaded machine, and far below the minute the eval would take.
  EXPECT_LT(s.seconds, 5.0);
  EXPECT_THAT(readFile(dir_ / "eval.log"), HasSubstr("interrupted by SIGINT"));
  EXPECT_EQ(snapshot(out), before);
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"eval"});  // no staging folder left
}

TEST_F(CliTest, SigtermStopsACompareWithStatus143AndNoOutput) {
  const fs::path out = dir_ / "cmp";
  const Stopped s =
      signalWhileRunning({"compare", "--root", source(""), "--scenarios", "s3,s2", "--runs", "2000",
                          "--configs", "improved-astar+rpp", "--out", out.string(), "--quiet"},
                         dir_ / "cmp.log", SIGTERM);
  ASSERT_TRUE(WIFEXITED(s.status)) << readFile(dir_ / "cmp.log");
  EXPECT_EQ(WEXITSTATUS(s.status), 143);
  EXPECT_LT(s.seconds, 5.0);
  EXPECT_TRUE(entries(dir_).empty()) << entries(dir_).front();
}

TEST_F(CliTest, SigkillAtAnyPointLeavesThePreviousOutputOrTheNewOneComplete) {
  const fs::path out = dir_ / "eval";
  const auto previous = [&] { ASSERT_EQ(run(evalLine(2, out)).code, 0); };
  // The new run's duration T, measured on this machine as it is loaded now; then kills at
  // fractions of T: while loading, running episodes, writing, or after it finished. Whatever
  // the moment, the folder holds one run's complete output.
  const std::size_t runs = 40;
  const auto t0 = Clock::now();
  const pid_t full = spawnOfnav(evalArgs(runs, out), dir_ / "eval.log");
  ASSERT_GT(full, 0);
  const int full_status = waitStatus(full);
  ASSERT_TRUE(WIFEXITED(full_status) && WEXITSTATUS(full_status) == 0);
  const double t_full = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(completeEvalRuns(out), runs);
  previous();
  int kept = 0, replaced = 0;
  for (const double f : {0.05, 0.3, 0.6, 0.85, 0.92, 0.96, 0.99, 1.0, 1.02, 1.05, 1.2}) {
    const pid_t pid = spawnOfnav(evalArgs(runs, out), dir_ / "eval.log");
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(f * t_full));
    ::kill(pid, SIGKILL);
    waitStatus(pid);
    ASSERT_TRUE(fs::is_directory(out)) << "killed at " << f << " T";
    const std::size_t found = completeEvalRuns(out);
    EXPECT_TRUE(found == 2 || found == runs) << found;
    (found == runs ? replaced : kept) += 1;
    // Besides the folder, at most the hidden staging folder of the killed run.
    for (const std::string& name : entries(dir_)) {
      EXPECT_TRUE(name == "eval" || name.rfind(".eval.ofnav-staging-", 0) == 0) << name;
    }
    if (found == runs) previous();  // the previous output again for the next kill
  }
  std::cout << "T = " << t_full << " s; kills that kept the previous output: " << kept
            << ", after the new one was in place: " << replaced << "\n";
  // The next run removes what a killed run left behind.
  previous();
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"eval"});
}

TEST_F(CliTest, AFailedWriteNamesTheFileAndTheReasonExits2AndKeepsThePreviousOutput) {
  // A full disk, as the process sees it: a file size limit makes write() fail (EFBIG) once a
  // file passes 4 KiB; runs.csv of 60 runs is about 45 KiB. SIGXFSZ is ignored, as it would be
  // for a write that fails with ENOSPC.
  const fs::path out = dir_ / "eval";
  ASSERT_EQ(run(evalLine(2, out)).code, 0);
  const auto before = snapshot(out);
  const std::string cmd = "ulimit -f 4; trap '' XFSZ; exec " + std::string(OFNAV_CLI) +
                          " eval --scenario " + source("scenarios/s3.yaml") +
                          " --runs 60 --seed 3 --quiet --out " + out.string() + " > '" +
                          (dir_ / "w.log").string() + "' 2>&1";
  const int status = std::system(("sh -c \"" + cmd + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = readFile(dir_ / "w.log");
  EXPECT_THAT(err, HasSubstr((out / "runs.csv").string() + ": write failed: File too large"));
  EXPECT_EQ(snapshot(out), before);
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"eval"});
}

TEST_F(CliTest, AFullDiskNamesTheFileWithExit2) {
  // A real ENOSPC: a 64 KiB tmpfs, mounted in a mount namespace of the command's own (so
  // nothing is left mounted), holding the output folder. Needs the right to make namespaces.
  if (std::system("unshare -m true > /dev/null 2>&1") != 0) GTEST_SKIP() << "no unshare -m";
  const fs::path disk = dir_ / "disk";
  fs::create_directories(disk);
  const std::string cmd = "unshare -m sh -c \"mount -t tmpfs -o size=64k tmpfs '" + disk.string() +
                          "' && exec " + OFNAV_CLI + " eval --scenario " +
                          source("scenarios/s3.yaml") + " --runs 300 --seed 3 --quiet --out '" +
                          (disk / "eval").string() + "'\" > '" + (dir_ / "d.log").string() +
                          "' 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  const std::string err = readFile(dir_ / "d.log");
  if (err.find("mount:") != std::string::npos) GTEST_SKIP() << err;
  EXPECT_EQ(WEXITSTATUS(status), 2) << err;
  EXPECT_THAT(err, HasSubstr((disk / "eval").string() + "/"));
  EXPECT_THAT(err, HasSubstr("No space left on device"));
}

TEST_F(CliTest, AFolderThatCannotBeWrittenIsNamedWithExit2) {
  // Permissions bind a user, not root (CI runs as root): run ofnav as `nobody` there.
  std::string as_user;
  if (::geteuid() == 0) {
    if (std::system("command -v setpriv > /dev/null") != 0) GTEST_SKIP() << "no setpriv";
    as_user = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  }
  const fs::path locked = dir_ / "locked";
  fs::create_directories(locked);
  const fs::path previous = locked / "previous";
  ASSERT_EQ(run(evalLine(2, previous)).code, 0);
  const auto before = snapshot(previous);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read |
                              fs::perms::others_exec);
  for (const fs::path& target : {locked / "new", previous}) {
    const std::string cmd = as_user + OFNAV_CLI + " eval --scenario " +
                            source("scenarios/s3.yaml") + " --runs 2 --seed 3 --quiet --out " +
                            target.string() + " > '" + (dir_ / "p.log").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << target;
    const std::string err = readFile(dir_ / "p.log");
    EXPECT_THAT(err, HasSubstr(target.string())) << err;
    EXPECT_THAT(err, HasSubstr("Permission denied")) << err;
  }
  EXPECT_FALSE(fs::exists(locked / "new"));
  EXPECT_EQ(snapshot(previous), before);
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_EQ(entries(locked), std::vector<std::string>{"previous"});
}

TEST_F(CliTest, AFolderOfOtherFilesIsNotReplaced) {
  // Replacing a folder replaces all of it: one that ofnav did not write is refused before
  // anything runs, and left as it was.
  const fs::path out = dir_ / "cmp";
  fs::create_directories(out);
  { std::ofstream(out / "notes.txt") << "x"; }
  const auto r =
      run("compare --root " + source("") +
          " --scenarios small_traffic --runs 1 --configs improved-astar+rpp --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--out: " + out.string()));
  EXPECT_THAT(r.err, HasSubstr("'notes.txt'"));
  EXPECT_EQ(snapshot(out), (std::map<std::string, std::string>{{"notes.txt", "x"}}));
}

TEST_F(CliTest, ARerunReplacesTheWholeOutputFolder) {
  // The folder holds one run's output: a scenario left out of the second compare leaves no
  // stale folder behind that COMPARE.md would not mention.
  const fs::path out = dir_ / "cmp";
  const std::string base = "compare --root " + source("") +
                           " --runs 1 --configs improved-astar+rpp --quiet --out " + out.string();
  ASSERT_EQ(run(base + " --scenarios small_traffic,s1").code, 0);
  EXPECT_TRUE(fs::exists(out / "s1" / "summary.json"));
  ASSERT_EQ(run(base + " --scenarios small_traffic").code, 0);
  EXPECT_FALSE(fs::exists(out / "s1"));
  EXPECT_TRUE(fs::exists(out / "small_traffic" / "summary.json"));
  EXPECT_THAT(readFile(out / ".ofnav-output"), HasSubstr("--scenarios small_traffic"));
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"cmp"});
}

TEST_F(CliTest, AnOutputFolderThatCannotBeMadeIsRefusedBeforeAnyWork) {
  // /proc takes no new folders, even from root: the refusal comes before any episode is run.
  const std::string out = "/proc/ofnav-no-such/out";
  std::vector<std::string> commands = {
      "eval --scenario " + source("scenarios/s1.yaml") + " --runs 1",
      "compare --root " + source("") + " --scenarios s1 --runs 1 --configs improved-astar+rpp",
      "reproduce --root " + source("") + " --runs 1"};
#ifdef OFNAV_HAVE_TORCH
  commands.push_back("train --config " + source("configs/train.yaml") + " --episodes 1");
#endif
  for (const std::string& c : commands) {
    const auto r = run(c + " --out " + out);
    EXPECT_EQ(r.code, 2) << c;
    EXPECT_THAT(r.err, HasSubstr("--out: " + out + ": cannot write in '/proc'")) << c;
    EXPECT_EQ(r.out, "") << c;
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("episode"))) << c;  // train's progress lines
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("configurations x"))) << c;  // compare's
    EXPECT_EQ(fileCount(), 0u) << c;
  }
}
