#include <gtest/gtest.h>

#include "robust_util.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace poegrasp::robust {
namespace fs = std::filesystem;

namespace {

std::pair<int, int> spawn(const std::vector<std::string>& args, const std::vector<std::string>& env) {
  int p[2];
  if (pipe(p) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, p[1], 1);
  posix_spawn_file_actions_adddup2(&fa, p[1], 2);
  posix_spawn_file_actions_addclose(&fa, p[0]);
  posix_spawn_file_actions_addclose(&fa, p[1]);
  std::vector<std::string> all{POEGRASP_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) envs.emplace_back(*e);
  envs.insert(envs.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (auto& e : envs) envp.push_back(e.data());
  envp.push_back(nullptr);
  // The child must start with SIGINT at its default disposition whatever the test runner set.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &def);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid;
  const int rc = posix_spawn(&pid, all[0].c_str(), &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(p[1]);
  if (rc != 0) throw std::runtime_error(std::string("posix_spawn failed: ") + std::strerror(rc));
  return {pid, p[0]};
}

RunResult finish(int pid, int fd, std::string out) {
  char buf[4096];
  ssize_t n;
  while ((n = read(fd, buf, sizeof buf)) > 0) out.append(buf, static_cast<size_t>(n));
  close(fd);
  int status = 0;
  waitpid(pid, &status, 0);
  RunResult r;
  r.output = std::move(out);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

}  // namespace

RunResult runCli(const std::vector<std::string>& args, const std::vector<std::string>& env) {
  auto [pid, fd] = spawn(args, env);
  return finish(pid, fd, "");
}

Child::Child(const std::vector<std::string>& args) { std::tie(pid_, fd_) = spawn(args, {}); }
Child::~Child() {
  if (!done_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    finish(pid_, fd_, "");
  }
}
bool Child::waitForLine(const std::string& text) {
  char buf[4096];
  while (buffer_.find(text) == std::string::npos) {
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n <= 0) return false;
    buffer_.append(buf, static_cast<size_t>(n));
  }
  return true;
}
void Child::signal(int sig) { kill(pid_, sig); }
RunResult Child::wait() {
  done_ = true;
  return finish(pid_, fd_, buffer_);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

namespace {
// The scratch directories of this test process, removed when it exits so that repeated runs do
// not pile up in /tmp; POEGRASP_KEEP_TEST_DIRS=1 keeps them for a look after a failure.
struct ScratchDirs {
  std::vector<fs::path> dirs;
  ~ScratchDirs() {
    if (const char* keep = std::getenv("POEGRASP_KEEP_TEST_DIRS"); keep && *keep && std::string(keep) != "0") return;
    std::error_code ec;
    for (const auto& d : dirs) fs::remove_all(d, ec);
  }
};
ScratchDirs& scratchDirs() {
  static ScratchDirs s;
  return s;
}
}  // namespace

std::string freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("poegrasp_robust_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  scratchDirs().dirs.push_back(d);
  return d.string();
}

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.dir = std::string(POEGRASP_BINARY_DIR) + "/robustness_fixture";
    x.model = x.dir + "/model.json";
    x.cloud = x.dir + "/mug.pcd";
    fs::create_directories(x.dir);
    // Each file is written atomically by poegrasp itself, so a racing process sees all or nothing.
    if (!fs::exists(x.model)) {
      const RunResult r = runCli({"-q", "learn", "--demo", std::string(POEGRASP_SOURCE_DIR) +
                                  "/hands/dlr_hit2/demonstrations/pinch.yaml", "--out", x.model});
      if (r.exit_code != 0) throw std::runtime_error("fixture: learn failed: " + r.output);
    }
    if (!fs::exists(x.cloud)) {
      const RunResult r = runCli({"-q", "scan", "--procedural", "mug", "--views", "1", "--seed", "1", "--out", x.cloud});
      if (r.exit_code != 0) throw std::runtime_error("fixture: scan failed: " + r.output);
    }
    return x;
  }();
  return f;
}

::testing::AssertionResult isInputError(const RunResult& r, const std::vector<std::string>& texts) {
  if (r.signal != 0) return ::testing::AssertionFailure() << "killed by signal " << r.signal << ":\n" << r.output;
  if (r.exit_code != 2) return ::testing::AssertionFailure() << "exit " << r.exit_code << ", wanted 2:\n" << r.output;
  std::istringstream in(r.output);
  std::string line, error_line;
  int error_lines = 0;
  while (std::getline(in, line))
    if (line.rfind("poegrasp: error: ", 0) == 0) {
      error_line = line;
      ++error_lines;
    }
  if (error_lines != 1) return ::testing::AssertionFailure() << error_lines << " 'poegrasp: error:' lines in:\n" << r.output;
  for (const auto& t : texts)
    if (error_line.find(t) == std::string::npos)
      return ::testing::AssertionFailure() << "no '" << t << "' in: " << error_line;
  return ::testing::AssertionSuccess();
}

std::vector<std::string> quickPlanArgs() {
  return {"--set", "planner.params.initial_candidates=300", "--set", "annealing.params.steps=30",
          "--set", "planner.params.query_kernels=300", "--set", "annealing.params.selection_steps=[1, 10]"};
}

}  // namespace poegrasp::robust
