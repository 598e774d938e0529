#pragma once
// Runs the real backsub binary and inspects what it leaves on disk.

#include <sys/types.h>

#include <string>
#include <vector>

namespace backsub::test {

struct RunResult {
  int exitCode = -1;
  std::string out;
  std::string err;
};

struct RunOptions {
  std::string cwd;         // empty: the test's own working directory
  std::string stdoutPath;  // empty: captured into RunResult::out
};

// Starts BACKSUB_EXE with args and its standard streams on these files (stdout and stderr are
// created or truncated), in `cwd` (empty: this directory); the caller waits for the pid.
pid_t spawnBacksub(const std::vector<std::string>& args, const std::string& stdinPath = "/dev/null",
                   const std::string& stdoutPath = "/dev/null",
                   const std::string& stderrPath = "/dev/null", const std::string& cwd = "");

// Runs BACKSUB_EXE with args; stdin is `input` (empty: /dev/null).
RunResult runBacksub(const std::vector<std::string>& args, const std::string& input = "",
                     const RunOptions& options = {});

// A fresh directory, removed with its contents on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  std::vector<std::string> entries() const;  // names, sorted, hidden ones included

 private:
  std::string path_;
};

std::string readFile(const std::string& path);
void writeFile(const std::string& path, const std::string& text);
std::vector<std::string> lines(const std::string& text);

}  // namespace backsub::test
