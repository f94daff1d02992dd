#pragma once
// Where the commands may write, decided in one place (docs/sweep.md, "Links and special
// files"): an output never replaces one of the command's inputs under any name (the same path,
// a symbolic or a hard link to it), never replaces anything but a regular file, and is never
// written through a symbolic link. `-` names standard output.
#include <span>
#include <string>
#include <string_view>

namespace facemote {

inline constexpr std::string_view kStandardOutput = "-";

// Why an existing directory entry of type `mode` (st_mode from lstat) may not be replaced by an
// output file: a link, a directory, a FIFO, a device or a socket; "" for a regular file.
std::string unreplaceableReason(unsigned mode);
// Why an existing entry of type `mode` (lstat) may not hold outputs: a link or not a directory;
// "" for a directory.
std::string unusableDirectoryReason(unsigned mode);

// Checks an output file before anything is computed. `path` is "-" (standard output, which must
// not be one of `inputs`) or a file name in an existing directory, naming nothing yet or a
// regular file that is none of `inputs`. Throws InputError naming `path` and why.
void checkOutputFile(const std::string& path, std::span<const std::string> inputs);

// Checks an output directory before anything is written: `dir` is new, or a directory holding
// none of `inputs` at any depth, in which each of `subdirs` (relative names) is absent or a
// directory, not a link. Throws InputError naming the path and why.
void checkOutputDirectory(const std::string& dir, std::span<const std::string> inputs,
                          std::span<const std::string> subdirs);

// Checks the files a command writes directly in an output directory (after
// checkOutputDirectory): each of `names` in `dir` is absent or a regular file, never a link, a
// directory or a special file. Throws InputError naming the path and why.
void checkOutputFilesIn(const std::string& dir, std::span<const std::string> names);

// Writes `content` to `path`: "-" is standard output; any other path gets writeFileAtomic.
// Throws IoError on a failed write.
void writeOutput(const std::string& path, std::string_view content);

}  // namespace facemote
