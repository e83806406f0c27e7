// Running a program of the build as a user would, in a fresh folder, with its stdout,
// stderr and exit status captured (the tests of the CLI, `facet sweep` and the llvmpipe peer).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace facet::test {

// A fresh folder per test case, removed afterwards.
struct TempFolder {
  std::filesystem::path path;
  explicit TempFolder(const std::string& tag) {
    static std::atomic<int> counter{0};
    path = std::filesystem::temp_directory_path() /
           ("facet-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ProgramRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs `program args` inside `folder` (relative paths in args land there), after `setup`
// (shell commands such as a ulimit) when given. Output is captured in cli.stdout and cli.stderr there.
inline ProgramRun run_program(const TempFolder& folder, const std::string& program, const std::string& args,
                              const std::string& setup = "") {
  const std::string command = "cd '" + folder.path.string() + "' && " + (setup.empty() ? "" : setup + " && ") + "'" +
                              program + "' " + args + " > cli.stdout 2> cli.stderr";
  const int status = std::system(command.c_str());
  ProgramRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(folder.path / "cli.stdout");
  run.err = slurp(folder.path / "cli.stderr");
  return run;
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace facet::test
