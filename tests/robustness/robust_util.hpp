// Helpers of the robustness tests: running the `poegrasp` binary with captured output and exit
// status, and a fixture directory (a small model and a scanned cloud) shared by the CLI tests.
#pragma once
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace poegrasp::robust {

struct RunResult {
  int exit_code = -1;   ///< the exit status when the process exited
  int signal = 0;       ///< the signal that killed it, 0 if none
  std::string output;   ///< stdout and stderr together
};

/// Runs POEGRASP_CLI with `args`, waits, captures stdout+stderr.
RunResult runCli(const std::vector<std::string>& args, const std::vector<std::string>& env = {});

/// A child process whose stderr (merged with stdout) is read line by line.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args);
  ~Child();
  /// Reads until a line containing `text` arrived (true) or the child closed its output (false).
  bool waitForLine(const std::string& text);
  void signal(int sig);
  RunResult wait();  ///< reads the rest, waits; output holds everything read

 private:
  int pid_ = -1, fd_ = -1;
  std::string buffer_;
  bool done_ = false;
};

/// The shared fixture: model.json (the shipped pinch demonstration learned) and mug.pcd (one
/// simulated view of the procedural mug), made once per build tree (atomically, so parallel test
/// processes may race safely).
struct Fixture {
  std::string dir, model, cloud;
};
const Fixture& fixture();

/// A fresh empty directory for one test.
std::string freshDir(const std::string& name);

/// The one-line message check of the CLI: exit 2, no signal, a line "poegrasp: error: ..."
/// containing every one of `texts`.
::testing::AssertionResult isInputError(const RunResult& r, const std::vector<std::string>& texts);

std::string readText(const std::string& path);
void writeText(const std::string& path, const std::string& text);

/// Overrides that make a plan take about a second: the reduced config of docs/robustness.md.
std::vector<std::string> quickPlanArgs();

}  // namespace poegrasp::robust
