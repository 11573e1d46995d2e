// Runs the built `bfar` binary (BFAR_EXE, defined by each CLI test target) the
// way a user would, or any shell command (mpirun), for the command-line
// contract tests of every folder.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace bfar::test {

/// The whole content of a file ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::size_t count_lines(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += c == '\n';
  return n;
}

/// A scratch folder for this test process, `<BFAR_TEST_TMP or the system
/// temp>/<prefix>-<pid>` (ctest runs each test in its own process, in
/// parallel, so the pid keeps them apart). Not created.
inline std::filesystem::path process_scratch(const std::string& prefix) {
  const char* env = std::getenv("BFAR_TEST_TMP");
  return std::filesystem::path(env != nullptr ? env
                                              : std::filesystem::temp_directory_path().string()) /
         (prefix + "-" + std::to_string(::getpid()));
}

struct CliResult {
  int status = -1;  ///< exit status (-1: killed by a signal, or never ran)
  int signal = 0;   ///< the signal that killed it (0: it exited)
  std::string out, err;
  nlohmann::json json() const { return nlohmann::json::parse(out); }
  int err_lines() const { return static_cast<int>(count_lines(err)); }
};

/// The signal a wait status reports: the child's own, or (`via_shell`) the
/// one a shell reports as 128 + N when it did not exec the command itself.
inline int signal_of(int status, bool via_shell) {
  if (WIFSIGNALED(status)) return WTERMSIG(status);
  if (via_shell && WIFEXITED(status) && WEXITSTATUS(status) > 128 && WEXITSTATUS(status) < 128 + 32)
    return WEXITSTATUS(status) - 128;
  return 0;
}

/// expect_signal for a command whose end by any signal is acceptable.
inline constexpr int kAnySignal = -1;

/// Runs a shell command, capturing stdout and stderr. A command killed by a
/// signal (a crash: SIGSEGV, SIGABRT, ...) fails the calling test here, so
/// that `EXPECT_NE(r.status, 0)` cannot pass on a crash; a test that sends
/// the signal itself passes `expect_signal`.
inline CliResult run_command(const std::string& command, int expect_signal = 0) {
  const std::filesystem::path err = std::filesystem::temp_directory_path() /
                                    ("bfar-cli-stderr-" + std::to_string(::getpid()));
  CliResult r;
  FILE* pipe = ::popen((command + " 2>" + err.string()).c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.signal = signal_of(status, true);
  r.status = r.signal == 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err);
  std::filesystem::remove(err);
  if (expect_signal != kAnySignal && r.signal != expect_signal)
    ADD_FAILURE() << "`" << command << "` was killed by signal " << r.signal << " ("
                  << ::strsignal(r.signal) << "), expected " << expect_signal << "; stderr:\n"
                  << r.err;
  return r;
}

/// A command started in the background, stdout and stderr going to files,
/// for tests that signal it mid-run (start_command, finish_command).
struct Background {
  pid_t pid = -1;
  std::string command;
  std::filesystem::path out, err;
};

/// Starts `command` through `sh -c 'exec ...'`, so pid is the command's own.
inline Background start_command(const std::string& command, const std::filesystem::path& dir) {
  Background b;
  b.command = command;
  b.out = dir / "background.out";
  b.err = dir / "background.err";
  const std::string line = "exec " + command + " >" + b.out.string() + " 2>" + b.err.string();
  b.pid = ::fork();
  if (b.pid == 0) {
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return b;
}

/// Whether the background command has ended (without reaping it).
inline bool has_exited(const Background& b) {
  siginfo_t info{};
  return ::waitid(P_PID, static_cast<id_t>(b.pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == b.pid;
}

/// Waits for the background command; a signal other than `expect_signal`
/// fails the test, as in run_command (an exit status above 128, such as
/// bfar's 130 after Ctrl-C, is a status here: the shell exec'd the command).
inline CliResult finish_command(const Background& b, int expect_signal = 0) {
  CliResult r;
  int status = 0;
  if (::waitpid(b.pid, &status, 0) != b.pid) {
    ADD_FAILURE() << "cannot wait for `" << b.command << "`";
    return r;
  }
  r.signal = signal_of(status, false);  // exec'd: the command's own status
  r.status = r.signal == 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(b.out);
  r.err = slurp(b.err);
  if (expect_signal != kAnySignal && r.signal != expect_signal)
    ADD_FAILURE() << "`" << b.command << "` was killed by signal " << r.signal << ", expected "
                  << expect_signal << "; stderr:\n"
                  << r.err;
  return r;
}

#ifdef BFAR_EXE
/// Runs `bfar ARGS` (with optional `VAR=value ...` assignments in front).
inline CliResult run_bfar(const std::string& args, const std::string& env = "") {
  return run_command(env + " " + BFAR_EXE + " " + args);
}
#endif

}  // namespace bfar::test
