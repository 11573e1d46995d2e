#include "bfar/eval/plot_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>

#include "bfar/io/atomic_file.hpp"
#include "bfar/core/error.hpp"

extern char** environ;  // POSIX: the process environment, copied for the child

#ifndef BFAR_PLOT_PYTHON
#define BFAR_PLOT_PYTHON ""
#endif

namespace bfar::eval::detail {
namespace {

namespace fs = std::filesystem;

/// A private directory under the system temporary directory, removed with
/// everything in it when the object goes away.
class TempDir {
 public:
  explicit TempDir(const std::string& target_name) {
    std::error_code ec;
    const fs::path base = fs::temp_directory_path(ec);
    std::string pattern = ((ec ? fs::path("/tmp") : base) / "bfar-plot-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw IoError(target_name, "cannot create a temporary directory for the plot data (" +
                                     pattern + "): " + std::strerror(errno));
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const noexcept { return path_; }

 private:
  fs::path path_;
};

/// The last non-empty line of a (small) text file, at most 300 characters.
std::string last_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) last = line;
  }
  if (last.size() > 300) last = last.substr(0, 297) + "...";
  return last;
}

/// environ without MPLBACKEND, plus MPLBACKEND=Agg (the strings stay owned by
/// `storage`).
std::vector<char*> child_environment(std::vector<std::string>& storage) {
  storage.clear();
  for (char** e = environ; e != nullptr && *e != nullptr; ++e)
    if (std::strncmp(*e, "MPLBACKEND=", 11) != 0) storage.emplace_back(*e);
  storage.emplace_back("MPLBACKEND=Agg");
  std::vector<char*> envp;
  for (std::string& s : storage) envp.push_back(s.data());
  envp.push_back(nullptr);
  return envp;
}

enum class Outcome { done, not_found, no_matplotlib };

struct Run {
  Outcome outcome = Outcome::done;
  std::string note;  ///< why the candidate was skipped
};

/// Runs `python -c SCRIPT kind data out format`, its stdout and stderr
/// going to `log`. Throws IoError(out, ...) when the script fails.
Run run_script(const std::string& python, std::string_view kind, const fs::path& data,
               const fs::path& out, const std::string& format, const fs::path& log) {
  std::vector<std::string> args = {python, "-c", kPlotScript, std::string(kind),
                                   data.string(), out.string(), format};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_storage;
  std::vector<char*> envp = child_environment(env_storage);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 2, 1);
  pid_t pid = 0;
  // posix_spawnp searches PATH for a bare name; glibc reports a failed exec
  // (no such interpreter) as the return value.
  const int spawned = ::posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(),
                                     envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned == ENOENT || spawned == EACCES || spawned == ENOTDIR)
    return {Outcome::not_found, python + ": " + std::strerror(spawned)};
  if (spawned != 0)
    throw IoError(out.string(), "cannot start " + python + ": " + std::strerror(spawned));

  int status = 0;
  pid_t waited = 0;
  do {
    waited = ::waitpid(pid, &status, 0);
  } while (waited < 0 && errno == EINTR);
  if (waited < 0)
    throw IoError(out.string(), "cannot wait for " + python + ": " + std::strerror(errno));
  if (WIFSIGNALED(status))
    throw IoError(out.string(), "plot script (" + python + ") killed by signal " +
                                    std::to_string(WTERMSIG(status)));
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 127) return {Outcome::not_found, python + ": cannot be run (exit 127)"};
  if (code == kMissingMatplotlibStatus) return {Outcome::no_matplotlib, python + ": " + last_line(log)};
  if (code != 0) {
    const std::string why = last_line(log);
    throw IoError(out.string(), "plot script failed (" + python + ", exit status " +
                                    std::to_string(code) + ")" + (why.empty() ? "" : ": " + why));
  }
  std::error_code ec;
  if (!fs::is_regular_file(out, ec) || fs::file_size(out, ec) == 0)
    throw IoError(out.string(), "plot script (" + python + ") wrote no figure");
  return {};
}

std::string format_of(const fs::path& target) {
  std::string ext = target.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png" || ext == ".pdf" || ext == ".svg") return ext.substr(1);
  throw IoError(target.string(), "unsupported plot format '" + target.extension().string() +
                                     "' (expected .png, .pdf or .svg)");
}

}  // namespace

std::vector<std::string> python_candidates() {
  const char* forced = std::getenv("BFAR_PYTHON");
  if (forced != nullptr && *forced != '\0') return {forced};
  std::vector<std::string> out;
  for (const char* c : {BFAR_PLOT_PYTHON, "python3", "/usr/bin/python3"})
    if (*c != '\0' && std::find(out.begin(), out.end(), c) == out.end()) out.emplace_back(c);
  return out;
}

void render_plot(const fs::path& target, std::string_view kind, const nlohmann::json& data) {
  const std::string name = target.string();
  const std::string format = format_of(target);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError(name, "the directory " + dir.string() +
                            (fs::exists(dir, ec) ? " is not a directory" : " does not exist"));

  TempDir work(name);
  const fs::path data_file = work.path() / "data.json";
  {
    std::ofstream out(data_file, std::ios::binary);
    out << data.dump();
    out.close();
    if (!out) throw IoError(name, "cannot write the plot data to " + data_file.string());
  }
  const fs::path log = work.path() / "python.log";
  io::write_atomically(target, [&](const fs::path& temp) {
    std::string tried;
    for (const std::string& python : python_candidates()) {
      const Run run = run_script(python, kind, data_file, temp, format, log);
      if (run.outcome == Outcome::done) return;
      tried += (tried.empty() ? "" : "; ") + run.note;
    }
    throw IoError(temp.string(), "no python3 with matplotlib found (tried " + tried +
                                     "); install python3-matplotlib or set BFAR_PYTHON");
  });
}

}  // namespace bfar::eval::detail
