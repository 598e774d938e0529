// The command under hostile or careless use: outputs that must not be lost or replaced, signals,
// killed runs, concurrent runs, results that are not finite, stdout that cannot be written.

#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_runner.h"
#include "test_scenarios.h"

extern char** environ;

namespace backsub::test {
namespace {

using nlohmann::json;

// A scenario without gravity whose run takes long enough to be signalled (a few seconds of RK4
// at most, far less when stopped) and writes one CSV row only at the very end.
json longQuietRun() {
  json s = goodScenario();
  s.erase("gravity");
  s["hub"]["r_BN_N"] = {0, 0, 0};
  s["simulation"] = {{"integrator", "rk4"}, {"dt", 1e-4}, {"duration", 1e4}, {"output_every", 2000000000}};
  return s;
}

json shortRun(double duration) {
  json s = goodScenario();
  s.erase("gravity");
  s["hub"]["r_BN_N"] = {0, 0, 0};
  s["simulation"] = {{"integrator", "rk4"}, {"dt", 0.01}, {"duration", duration}, {"output_every", 1}};
  return s;
}

// Exit status as the shell reports it; SIGKILLs and fails a run that outlives `patience` (a
// hang, not a timing claim: the runs here stop within milliseconds of their signal).
int waitFor(pid_t pid, std::chrono::seconds patience = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + patience;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ADD_FAILURE() << "backsub did not stop";
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits until the run has loaded its scenario and is integrating (it has opened its outputs).
void waitUntilRunning(pid_t pid, const std::string& outputFolder) {
  const std::string fdDir = "/proc/" + std::to_string(pid) + "/fd/";
  for (int i = 0; i < 6000; ++i) {
    for (int fd = 3; fd < 16; ++fd) {
      char target[4096];
      const ssize_t n = ::readlink((fdDir + std::to_string(fd)).c_str(), target, sizeof target - 1);
      if (n > 0 && std::string(target, static_cast<std::size_t>(n)).rfind(outputFolder, 0) == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        return;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "backsub never opened an output in " << outputFolder;
}

mode_t modeOf(const std::string& path, bool followLinks = false) {
  struct stat st {};
  if ((followLinks ? ::stat(path.c_str(), &st) : ::lstat(path.c_str(), &st)) != 0) return 0;
  return st.st_mode;
}

// Used to pass (a bare name is left relative by weakly_canonical, "./a.csv" made absolute), and
// the final JSON replaced the history.
TEST(Outputs, OneFileSpeltTwoWaysIsRefused) {
  const TempDir dir;
  writeFile(dir.file("s.json"), shortRun(0.1).dump());
  ::mkdir(dir.file("sub").c_str(), 0755);
  for (const auto& [out, final] : std::vector<std::pair<std::string, std::string>>{
           {"a.csv", "./a.csv"}, {"a.csv", "sub/../a.csv"}, {dir.file("a.csv"), "a.csv"}}) {
    const RunResult r = runBacksub({"simulate", "s.json", "--out", out, "--final", final}, "",
                                   RunOptions{dir.path(), ""});
    EXPECT_EQ(r.exitCode, 2) << out << " " << final << ": " << r.err;
    EXPECT_NE(r.err.find("same file"), std::string::npos) << r.err;
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"s.json", "sub"}));
  }
  const RunResult r = runBacksub({"simulate", "s.json", "--out", "./s.json"}, "", RunOptions{dir.path(), ""});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("overwrite the scenario"), std::string::npos) << r.err;
}

// A FIFO used to be replaced by a regular file; it must be written through, as a device is.
TEST(Outputs, FifoIsWrittenThroughAndStaysAFifo) {
  const TempDir dir;
  writeFile(dir.file("s.json"), shortRun(0.05).dump());
  ASSERT_EQ(::mkfifo(dir.file("pipe").c_str(), 0644), 0);
  std::string received;
  std::thread reader([&] { received = readFile(dir.file("pipe")); });
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file("pipe")});
  reader.join();
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(S_ISFIFO(modeOf(dir.file("pipe"))));
  const std::vector<std::string> rows = lines(received);
  ASSERT_EQ(rows.size(), 7u) << received;  // header, t = 0 and 5 steps
  EXPECT_EQ(rows[0].rfind("t,r_BN_N_0,", 0), 0u);
  EXPECT_EQ(rows[6].rfind("0.05,", 0), 0u);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"pipe", "s.json"}));
}

// A symbolic link used to be replaced by a regular file (and, as root, --out /dev/null would
// have replaced the system's /dev/null). Links are followed: to a device, written through; to a
// file, the file is replaced and the link stays.
TEST(Outputs, SymbolicLinksAreFollowed) {
  const TempDir dir;
  writeFile(dir.file("s.json"), shortRun(0.05).dump());
  ASSERT_EQ(::symlink("/dev/null", dir.file("null").c_str()), 0);
  ::mkdir(dir.file("real").c_str(), 0755);
  writeFile(dir.file("real/f.json"), "old");
  ASSERT_EQ(::symlink("real/f.json", dir.file("f.json").c_str()), 0);
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file("null"),
                                  "--final", dir.file("f.json")});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(S_ISLNK(modeOf(dir.file("null"))));
  EXPECT_TRUE(S_ISCHR(modeOf("/dev/null")));
  EXPECT_TRUE(S_ISLNK(modeOf(dir.file("f.json"))));
  EXPECT_EQ(json::parse(readFile(dir.file("real/f.json")))["simulation"]["duration"], 0.05);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"f.json", "null", "real", "s.json"}));
  // A link to nothing is refused rather than replaced.
  ASSERT_EQ(::symlink("nowhere/x.csv", dir.file("dangling").c_str()), 0);
  const RunResult d = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file("dangling")});
  EXPECT_EQ(d.exitCode, 2) << d.err;
  EXPECT_NE(d.err.find("symbolic link to nothing"), std::string::npos) << d.err;
  EXPECT_TRUE(S_ISLNK(modeOf(dir.file("dangling"))));
}

// A replaced file used to get the umask's mode; a read-only one was replaced anyway.
TEST(Outputs, ReplacedFilesKeepTheirModeAndReadOnlyOnesAreRefused) {
  const TempDir dir;
  writeFile(dir.file("s.json"), shortRun(0.05).dump());
  writeFile(dir.file("h.csv"), "old");
  ASSERT_EQ(::chmod(dir.file("h.csv").c_str(), 0640), 0);
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file("h.csv")});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(modeOf(dir.file("h.csv")) & 07777, 0640u);
  EXPECT_EQ(lines(readFile(dir.file("h.csv"))).size(), 7u);

  writeFile(dir.file("f.json"), "keep me");
  ASSERT_EQ(::chmod(dir.file("f.json").c_str(), 0444), 0);
  const RunResult ro = runBacksub({"simulate", dir.file("s.json"), "--final", dir.file("f.json")});
  EXPECT_EQ(ro.exitCode, 2) << ro.err;
  EXPECT_NE(ro.err.find("f.json: is read-only"), std::string::npos) << ro.err;
  EXPECT_EQ(readFile(dir.file("f.json")), "keep me");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"f.json", "h.csv", "s.json"}));
}

// The temporary name used to be ".NAME.tmp.PID", longer than NAME_MAX for a 254-character name.
TEST(Outputs, LongestNamesWork) {
  const TempDir dir;
  writeFile(dir.file("s.json"), shortRun(0.05).dump());
  const std::string name = std::string(250, 'h') + ".csv";
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file(name)});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{name, "s.json"}));
}

// SIGINT/SIGTERM used to be noticed only at output times: with one output at the end of a
// long run, only SIGKILL stopped it.
TEST(Signals, TermAndIntStopARunBetweenOutputs) {
  for (const int signal : {SIGTERM, SIGINT}) {
    const TempDir dir, input;  // the scenario elsewhere: an open file in dir means outputs exist
    writeFile(input.file("s.json"), longQuietRun().dump());
    writeFile(dir.file("h.csv"), "earlier");
    const pid_t pid = spawnBacksub({"simulate", input.file("s.json"), "--out", dir.file("h.csv"),
                                    "--final", dir.file("f.json")});
    waitUntilRunning(pid, dir.path());
    ::kill(pid, signal);
    EXPECT_EQ(waitFor(pid), 1) << "stopped through the handler, which removes the temporaries";
    EXPECT_EQ(readFile(dir.file("h.csv")), "earlier");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"h.csv"});
  }
}

// SIGKILL used to leave ".h.csv.tmp.PID" behind for good (110 MB seen). The temporary now has
// no name until complete, and named leftovers of dead runs are swept.
TEST(Signals, KilledRunsLeaveNothingBehind) {
  const TempDir dir, input;
  writeFile(input.file("s.json"), longQuietRun().dump());
  const pid_t pid = spawnBacksub({"simulate", input.file("s.json"), "--out", dir.file("h.csv")});
  waitUntilRunning(pid, dir.path());
  ::kill(pid, SIGKILL);
  EXPECT_EQ(waitFor(pid), 128 + SIGKILL);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{});

  // A leftover of a process that no longer exists, in this program's naming.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string stale = ".backsub-" + std::to_string(dead) + "-0.tmp";
  writeFile(dir.file(stale), "stale");
  writeFile(dir.file(".backsub-notes.tmp"), "not ours");
  writeFile(dir.file("s2.json"), shortRun(0.05).dump());
  const RunResult r = runBacksub({"simulate", dir.file("s2.json"), "--out", dir.file("h.csv")});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{".backsub-notes.tmp", "h.csv", "s2.json"}));
}

// Concurrent runs on the same outputs used to mix: the CSV of one run, the final file of another.
TEST(Concurrency, EachRunsOutputsComeFromOneRun) {
  const TempDir dir;
  std::vector<std::string> scenarios;
  for (int i = 0; i < 4; ++i) {
    scenarios.push_back(dir.file("s" + std::to_string(i) + ".json"));
    writeFile(scenarios.back(), shortRun(0.01 * (i + 1)).dump());
  }
  for (int round = 0; round < 10; ++round) {
    std::vector<pid_t> pids;
    for (const std::string& s : scenarios) {
      pids.push_back(spawnBacksub({"simulate", s, "--out", dir.file("h.csv"), "--final", dir.file("f.json")}));
    }
    for (const pid_t pid : pids) EXPECT_EQ(waitFor(pid), 0);
    const double duration = json::parse(readFile(dir.file("f.json")))["simulation"]["duration"];
    const std::vector<std::string> rows = lines(readFile(dir.file("h.csv")));
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(std::stod(rows.back().substr(0, rows.back().find(','))), duration) << "round " << round;
  }
}

// gravity.mu = 1e308 used to exit 0 with -inf/nan energy in every row and "drift nan".
TEST(Results, NonFiniteDiagnosticsFailTheRun) {
  const TempDir dir;
  json s = shortRun(0.05);
  s["hub"]["r_BN_N"] = {1, 0, 0};  // the potential -mu m / r overflows to -inf
  s["gravity"] = {{"mu", 1e308}};
  writeFile(dir.file("s.json"), s.dump());
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file("h.csv")});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("non-finite at t = 0 s"), std::string::npos) << r.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"s.json"});
  const RunResult v = runBacksub({"validate", dir.file("s.json")});
  EXPECT_EQ(v.exitCode, 2) << v.err;
  EXPECT_NE(v.err.find("cannot be run"), std::string::npos) << v.err;
}

// `validate` used to say ok for these, which `derivatives` and `simulate` then failed on.
TEST(Validate, ScenariosThatCannotRunAreRefused) {
  const TempDir dir;
  // A hub of 1e300 kg, and a lone hub so light that 1e10 N accelerates it beyond double range.
  for (const double mass : {1e300, 1e-300, 5e-324}) {
    json s = shortRun(0.05);
    s["hub"]["mass"] = mass;
    if (mass < 1) {
      for (const char* list : {"hinged_rigid_bodies", "linear_spring_mass_dampers"}) s.erase(list);
      s["external"]["force_B"] = {1e10, 0, 0};
    }
    writeFile(dir.file("s.json"), s.dump());
    const RunResult d = runBacksub({"derivatives", dir.file("s.json")});
    ASSERT_NE(d.exitCode, 0) << "the premise: this scenario cannot run (mass " << mass << ")";
    const RunResult v = runBacksub({"validate", dir.file("s.json")});
    EXPECT_EQ(v.exitCode, 2) << mass << ": " << v.err;
    EXPECT_NE(v.err.find("s.json: cannot be run"), std::string::npos) << v.err;
    EXPECT_EQ(v.out, "");
  }
}

// A panel of stiffness k = 3e4 about a hinge 1.5 m out: its natural period is a fraction of a
// second, and dt = 0.1 s drifts energy by tens of percent without any error.
TEST(Validate, WarnsWhenTheStepIsLongAgainstTheFastestPeriod) {
  const TempDir dir;
  json s = shortRun(1.0);
  s["hinged_rigid_bodies"][0]["k"] = 3e4;
  s["simulation"]["dt"] = 0.1;
  writeFile(dir.file("coarse.json"), s.dump());
  const RunResult coarse = runBacksub({"validate", dir.file("coarse.json")});
  EXPECT_EQ(coarse.exitCode, 0) << coarse.err;
  EXPECT_EQ(coarse.out, "ok\n");
  EXPECT_EQ(coarse.err.rfind("backsub: warning: simulation.dt = 0.1 s", 0), 0u) << coarse.err;
  s["simulation"]["dt"] = 0.005;
  writeFile(dir.file("fine.json"), s.dump());
  const RunResult fine = runBacksub({"validate", dir.file("fine.json")});
  EXPECT_EQ(fine.exitCode, 0) << fine.err;
  EXPECT_EQ(fine.err, "");
}

// Writing to a full stdout used to exit 1 silently (simulate, derivatives) or 0 (validate, help).
TEST(Stdout, WriteErrorsAreReported) {
  const TempDir dir;
  writeFile(dir.file("s.json"), shortRun(0.05).dump());
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", dir.file("s.json")},
        std::vector<std::string>{"derivatives", dir.file("s.json")},
        std::vector<std::string>{"validate", dir.file("s.json")}, std::vector<std::string>{"help"}}) {
    const RunResult r = runBacksub(args, "", RunOptions{"", "/dev/full"});
    EXPECT_EQ(r.exitCode, 1) << args[0] << ": " << r.err;
    EXPECT_EQ(r.err, "backsub: cannot write to standard output: No space left on device\n") << args[0];
  }
}

}  // namespace
}  // namespace backsub::test
