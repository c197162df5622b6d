#pragma once
/// \file
/// Runs one of the plot scripts in tools/ (`python3 tools/<script> args...`) without a shell,
/// so that file names may hold any character. A missing script, python3 or matplotlib is a
/// warning on stderr, never an error: the JSON and CSV files are a command's results, the
/// pictures a convenience. Used by `fetire bounce` and `fetire rig`.

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#ifndef FETIRE_TOOLS_DIR
#define FETIRE_TOOLS_DIR "" // set by tools/CMakeLists.txt; without it there is no plot script
#endif

extern char** environ;

namespace fetire::cli {

/// \param command the subcommand's name for the warnings ("fetire rig")
/// \param script  the script's file name in tools/ ("plot-rig.py")
/// \param args    its arguments
/// \return true if the script ran and exited with 0
inline bool run_plot_script(const std::string& command, const std::string& script,
                            const std::vector<std::string>& args) {
  const std::filesystem::path path = std::filesystem::path(FETIRE_TOOLS_DIR) / script;
  std::error_code ignored;
  if (!std::filesystem::exists(path, ignored)) {
    std::cerr << command << ": warning: no plot: " << path << " not found (run tools/" << script << " by hand)\n";
    return false;
  }
  std::vector<std::string> words{"python3", path.string()};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawn_error = posix_spawnp(&pid, "python3", nullptr, nullptr, argv.data(), environ);
  if (spawn_error != 0) {
    std::cerr << command << ": warning: no plot: cannot run python3 (" << std::strerror(spawn_error)
              << "); install python3 and python3-matplotlib\n";
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  std::cerr << command << ": warning: no plot: " << script << " failed (see above; it needs python3-matplotlib)\n";
  return false;
}

} // namespace fetire::cli
