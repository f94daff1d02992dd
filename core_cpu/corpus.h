#pragma once
// A nested corpus of clips (`--recursive`): every .fap file below the directories given, each
// named by its path relative to the directory it was found in, so outputs keep the corpus's
// layout (docs/sweep.md, "Corpora").
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace facemote {

// The deepest directory below a given one that is searched, and the most clips a corpus holds.
inline constexpr std::size_t kMaxCorpusDepth = 32;
inline constexpr std::size_t kMaxCorpusClips = 1'000'000;

struct CorpusClip {
  std::string path;  // to read: the argument, or the argument / the relative path
  std::string name;  // the output directory wanted: "actors/a/beg" for actors/a/beg.fap
};

// A file argument is taken as given (named by its stem); a directory gives every regular file
// ending in .fap below it, at most kMaxCorpusDepth levels down, sorted by relative path. Links
// to directories are not followed (the corpus is the tree as it is), and neither `exclude` (the
// output directory, when it is inside the corpus) nor any directory holding a run (run.json) is
// entered, so outputs are never read back as clips. Throws InputError for a missing
// path, a directory without .fap files, a tree deeper or larger than the bounds, or one file
// reached twice.
std::vector<CorpusClip> expandCorpus(std::span<const std::string> arguments,
                                     const std::string& exclude);

}  // namespace facemote
