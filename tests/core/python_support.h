#pragma once
// Running python3 from a core test, to check outputs with code that is not facemote's. A test that
// needs python3 or numpy fails, never skips, when they are missing: scripts/setup.sh installs them.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace facemote::test {

struct CommandResult {
  int status = -1;     // the exit status, or -1 when the command did not exit normally
  std::string output;  // stdout and stderr together
};

// Runs `command` with /bin/sh and collects what it prints.
inline CommandResult runCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
    result.output.append(buffer, n);
  }
  const int status = ::pclose(pipe);
  if (status != -1 && WIFEXITED(status)) result.status = WEXITSTATUS(status);
  return result;
}

// The python3 to run, FACEMOTE_PYTHON3 in tests/CMakeLists.txt, quoted for the shell.
inline std::string python3() {
  return std::string("'") + FACEMOTE_PYTHON3 + "'";
}

// A source file of this project, by its path from the repository root.
inline std::string sourcePath(const std::string& relative) {
  return std::string(FACEMOTE_SOURCE_DIR) + "/" + relative;
}

}  // namespace facemote::test
