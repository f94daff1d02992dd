// libFuzzer target: what a resume, another shard or `dataset finish` reads back from an output
// directory, which anyone who can write there may have changed, takes any bytes without
// crashing and refuses what it refuses with an InputError, never another exception. Each input
// is tried as a manifest (ManifestReader, every line), as run.json (readRunIdentity, then its
// job count and its difference from itself, which must be none) and as the start of an .npy file
// (parseNpyHeader; a header that parses is written again by npyHeader and must parse to the same
// dtype and shape).
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core_cpu/directory.h"
#include "core_cpu/error.h"
#include "core_cpu/manifest_reader.h"
#include "core_cpu/npy_file.h"
#include "core_cpu/run_identity.h"

namespace {

using namespace facemote;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "%s\n", what);
  std::abort();
}

const char* const kFiles[] = {"manifest.jsonl", "run.json"};
char scratchPath[] = "/tmp/facemote_fuzz_dataset.XXXXXX";

void removeScratch() {
  for (const char* name : kFiles) ::unlink((std::string(scratchPath) + "/" + name).c_str());
  ::rmdir(scratchPath);
}

// A directory of this process's own, made once and removed at exit: the readers take files in a
// Directory.
const Directory& scratch() {
  static const Directory dir = [] {
    if (::mkdtemp(scratchPath) == nullptr) fail("cannot make a scratch directory");
    std::atexit(removeScratch);
    return Directory::open(scratchPath);
  }();
  return dir;
}

void writeFile(const char* name, std::string_view bytes) {
  const int fd = ::openat(scratch().fd(), name, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) fail("cannot write a scratch file");
  const bool written =
      ::write(fd, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size());
  ::close(fd);
  if (!written) fail("cannot write a scratch file");
}

void tryManifest(std::string_view bytes) {
  writeFile("manifest.jsonl", bytes);
  try {
    ManifestReader reader(scratch(), "manifest.jsonl");
    ManifestRecord record;
    while (reader.next(record, 1000000)) {
      if (record.job >= 1000000) fail("a manifest job past the run's jobs was taken");
    }
  } catch (const InputError&) {
  }
}

void tryRunIdentity(std::string_view bytes) {
  writeFile("run.json", bytes);
  try {
    const std::optional<RunIdentity> identity = readRunIdentity(scratch());
    if (!identity) fail("run.json was written but not found");
    runJobs(*identity, "run.json");
    if (!identityDifference(*identity, *identity).empty()) fail("run.json differs from itself");
  } catch (const InputError&) {
  }
}

void tryNpyHeader(std::string_view bytes) {
  NpyHeader header;
  try {
    header = parseNpyHeader(bytes, "input.npy");
  } catch (const InputError&) {
    return;
  }
  const NpyHeader again = parseNpyHeader(npyHeader(header.dtype, header.shape), "again.npy");
  if (again.dtype != header.dtype || again.shape != header.shape)
    fail("an .npy header changed through npyHeader and parseNpyHeader");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  tryManifest(bytes);
  tryRunIdentity(bytes);
  tryNpyHeader(bytes);
  return 0;
}
