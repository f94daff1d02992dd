#pragma once
// The message of the InputError a piece of code throws, for tests of the messages users read.
#include <functional>
#include <string>

#include "core_cpu/error.h"

namespace facemote::test {

// What `run` throws as InputError, or "" when it throws none.
inline std::string inputErrorOf(const std::function<void()>& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace facemote::test
