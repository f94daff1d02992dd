#pragma once
// Independent items on worker threads, in any order: the per-clip preparation of a run (its
// masks, ranges and NumPy rows), where one core took ~0.9 s of W2's 7.7 s (docs/performance.md).
//
//   forEachItem(clips.size(), threads, [&](std::size_t c) { prepare(clips[c], out[c]); });
//
// Each item runs once, on the calling thread or one of `threads` - 1 helpers, taken in turn so
// that uneven items balance. An item's exception stops the taking of new ones, but every item
// before it has been taken and runs; so the exception rethrown, that of the lowest failed item,
// is the one a loop in order would have thrown.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace facemote {

inline void forEachItem(std::size_t count, unsigned threads,
                        const std::function<void(std::size_t item)>& run) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(count);
  const auto work = [&] {
    while (!failed) {  // checked before taking: an item taken always runs
      const std::size_t i = next++;
      if (i >= count) return;
      try {
        run(i);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  {
    const std::size_t helpers = std::min<std::size_t>(std::max(threads, 1u), count) - (count > 0);
    std::vector<std::jthread> pool;
    for (std::size_t t = 0; t < helpers; ++t) pool.emplace_back(work);
    work();
  }  // joined
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace facemote
