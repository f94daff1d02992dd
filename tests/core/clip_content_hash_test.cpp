// A clip's content hash, which a run's identity lists for each clip so that a resume refuses
// changed inputs: pinned (a change of its form must be deliberate: old runs' identities would
// stop matching), alike for the same clip in another text dialect, and different for any change
// of what the reader keeps: a value, a mask bit, a field of FAP 1 or 2, the header. And the hash
// of bytes in pieces, as the NumPy writer makes a job's, which the manifests list.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core_cpu/content_hash.h"
#include "core_cpu/fap_io.h"
#include "core_cpu/synth.h"

namespace facemote {
namespace {

TEST(ClipContentHash, IsPinned) {
  EXPECT_EQ(clipContentHash(synthesizeClip({.seed = 1, .frames = 50})),
            "xxh3-128:5041cf44b899c5dc54d5f5eb4bdb6ac0");
}

TEST(ClipContentHash, IsTheSameForTheSameClipInAnotherDialect) {
  const Clip clip = synthesizeClip({.seed = 2, .frames = 30});
  const std::string text = formatFap(clip);
  std::string crlf;
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Clip lf = parseFap(text, "lf.fap");
  const Clip other = parseFap("# a comment\n" + crlf, "crlf.fap");
  ASSERT_NE(lf.dialect.crlf, other.dialect.crlf);
  EXPECT_EQ(clipContentHash(lf), clipContentHash(other));
  EXPECT_EQ(clipContentHash(lf), clipContentHash(clip));
}

TEST(ClipContentHash, DiffersForAnyChangeOfWhatTheReaderKeeps) {
  Clip base = synthesizeClip({.seed = 3, .frames = 40});
  base.setMasked(7, 1, true);
  base.setViseme(7, {1, 2, 0.5f, 0});
  base.setMasked(9, 2, true);
  base.setExpression(9, {1, 30, 2, 10, 0, 0});
  const std::string hash = clipContentHash(base);
  const std::vector<std::pair<const char*, std::function<void(Clip&)>>> changes{
      {"a value by one ulp",
       [](Clip& c) { c.value(20, 5) = std::nextafter(c.value(20, 5), 1e9f); }},
      {"a mask bit", [](Clip& c) { c.setMasked(39, 68, !c.masked(39, 68)); }},
      {"a viseme field",
       [](Clip& c) {
         c.setViseme(7, {1, 2, 0.25f, 0});
       }},
      {"an expression field",
       [](Clip& c) {
         c.setExpression(9, {1, 30, 2, 11, 0, 0});
       }},
      {"the fps", [](Clip& c) { c.fps = 30; }},
      {"a frame fewer", [](Clip& c) { c.resize(39); }},
      {"the name", [](Clip& c) { c.name += "x"; }},
      {"the version", [](Clip& c) { c.version = "2.0"; }},
  };
  for (const auto& [what, change] : changes) {
    Clip changed = base;
    change(changed);
    EXPECT_NE(clipContentHash(changed), hash) << what;
  }
}

// A job's hash, as the NumPy writer makes it a piece at a time, is the one-shot hash of its bytes
// (and xxhsum -H2's, as the manifests say), wherever the pieces split them.
TEST(ContentHasher, InPiecesIsTheWholeHash) {
  EXPECT_EQ(contentHash("abc"), "xxh3-128:06b05ab6733a618578af5f94892f3950");
  std::string bytes(300'000, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 131 % 251);
  const std::string whole = contentHash(bytes);
  for (const std::size_t piece :
       {std::size_t{1}, std::size_t{63}, std::size_t{65536}, bytes.size()}) {
    ContentHasher hasher;
    for (std::size_t at = 0; at < bytes.size(); at += piece) {
      hasher.update(std::string_view(bytes).substr(at, piece));
    }
    EXPECT_EQ(hasher.hash(), whole) << piece;
    hasher.reset();  // as new: the writer keeps one for every job
    hasher.update("abc");
    EXPECT_EQ(hasher.hash(), contentHash("abc")) << piece;
  }
}

}  // namespace
}  // namespace facemote
