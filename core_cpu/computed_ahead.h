#pragma once
// Items computed ahead on worker threads and taken by the caller in order: how the CPU backend
// runs jobs and the Vulkan backend unpacks outputs on every core while the sink still gets each
// output in order, on the calling thread.
//
//   std::vector<Clip> slots(2 * threads);
//   ComputedAhead<Clip> ahead(jobs, slots, threads, [&](std::size_t j, Clip& out) { ... });
//   for (std::size_t j = 0; j < jobs; ++j) ahead.take(j, [&](Clip& out) { sink(j, out); });
//
// Item i is computed into slots[i % slots.size()], and only once item i - slots.size() has been
// taken, so memory is bounded by the slots. An item's exception comes back from its take(), after
// every item before it. Destroying it early (the caller's own error) drops the items not started.
#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

namespace facemote {

template <class Slot>
class ComputedAhead {
 public:
  using Compute = std::function<void(std::size_t item, Slot& slot)>;

  // Starts `threads` workers (at least one) over items [0, count).
  ComputedAhead(std::size_t count, std::span<Slot> slots, unsigned threads, Compute compute)
      : count_(count), slots_(slots), states_(slots.size()), compute_(std::move(compute)) {
    for (unsigned t = 0; t < std::max(threads, 1u); ++t) workers_.emplace_back([this] { work(); });
  }
  ~ComputedAhead() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    workers_.clear();  // joins: a worker finishes its item first
  }
  ComputedAhead(const ComputedAhead&) = delete;
  ComputedAhead& operator=(const ComputedAhead&) = delete;

  // Waits for item i (the next in order), hands its slot to `use`, frees the slot; rethrows the
  // item's exception instead.
  template <class Use>
  void take(std::size_t i, Use&& use) {
    State& state = states_[i % states_.size()];
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return state.ready; });
    }
    if (state.error) std::rethrow_exception(state.error);
    use(slots_[i % slots_.size()]);
    {
      const std::lock_guard lock(mutex_);
      state.ready = false;
      ++taken_;
    }
    changed_.notify_all();
  }

 private:
  struct State {
    std::exception_ptr error;
    bool ready = false;  // under mutex_: the slot (or error) holds its item
  };

  void work() {
    for (;;) {
      std::size_t i = 0;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock,
                      [&] { return stop_ || next_ >= count_ || next_ < taken_ + slots_.size(); });
        if (stop_ || next_ >= count_) return;
        i = next_++;
      }
      State& state = states_[i % states_.size()];
      state.error = nullptr;
      try {
        compute_(i, slots_[i % slots_.size()]);
      } catch (...) {
        state.error = std::current_exception();
      }
      {
        const std::lock_guard lock(mutex_);
        state.ready = true;
      }
      changed_.notify_all();
    }
  }

  std::size_t count_;
  std::span<Slot> slots_;
  std::vector<State> states_;
  Compute compute_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t next_ = 0;   // the next item a worker takes
  std::size_t taken_ = 0;  // the items the caller has taken
  bool stop_ = false;
  std::vector<std::jthread> workers_;  // last: joined before the rest is destroyed
};

}  // namespace facemote
