#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cdpr/io/controller_registry.hpp"
#include "cdpr/io/study.hpp"
#include "commands.hpp"

extern char** environ;

namespace cdpr::cli {
namespace {

std::string python_interpreter() {
  if (const char* env = std::getenv("CDPR_PYTHON"); env != nullptr && *env) return env;
  // Debian's python3-matplotlib serves /usr/bin/python3; another python3 may come first on PATH.
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

}  // namespace

int run_python_module(const std::string& module, const std::string& dir) {
  const std::string python = python_interpreter();
  const std::string pythonpath = io::study_python_dir();
  ::setenv("PYTHONPATH", pythonpath.c_str(), 1);
  // The controller registry (name<TAB>label per line, in order): the figures of a campaign, which
  // has no scenario.json, colour the controllers as `compare` does.
  std::string registry;
  for (const io::ControllerEntry& e : io::controller_registry())
    registry += std::string(e.name) + "\t" + std::string(e.label) + "\n";
  ::setenv("CDPR_CONTROLLER_LABELS", registry.c_str(), 1);
  std::vector<std::string> args = {python, "-m", module, dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace cdpr::cli
