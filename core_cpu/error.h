#pragma once
// One error model for bad input: every message names the file and line and what was expected.
#include <stdexcept>
#include <string>

namespace facemote {

// Bad user input (a FAP file, a table, a parameter). The CLI maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  // "FILE:LINE: MESSAGE"; line 0 means the error is about the file as a whole ("FILE: MESSAGE").
  InputError(const std::string& file, int line, const std::string& message)
      : std::runtime_error(format(file, line, message)) {}
  explicit InputError(const std::string& message) : std::runtime_error(message) {}

 private:
  static std::string format(const std::string& file, int line, const std::string& message) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
  }
};

}  // namespace facemote
