#pragma once
// The text of an errno value ("No such file or directory"), for messages about system calls.
#include <string>
#include <system_error>

namespace facemote {

inline std::string errnoText(int err) {
  return std::error_code(err, std::generic_category()).message();
}

}  // namespace facemote
