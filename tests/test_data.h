#pragma once
// Where tests find the shared FAP files and the build tree. A missing shared folder fails tests.
#include <string>
#include <vector>

namespace facemote::test {

// ../shared/data/fap, as configured at build time.
std::string sharedDataDir();
// The six real Xface clips.
std::vector<std::string> realClips();
// Every shared .fap file: the real clips and the crafted dialects.
std::vector<std::string> allSharedFiles();
// A fresh empty temporary directory, unique per call.
std::string tempDir();

}  // namespace facemote::test
