#pragma once
// Items computed on worker threads and delivered in order: how the CPU backend runs jobs and the
// Vulkan backend unpacks outputs on every core while the sink still gets one output at a time, in
// job order.
//
//   std::vector<Clip> slots(2 * threads);
//   OrderedAhead<Clip>(jobs, slots, threads,
//                      [&](std::size_t j, Clip& out) { compute(j, out); },
//                      [&](std::size_t j, Clip& out) { sink(j, out); })
//       .wait();
//
// Item i is computed into slots[i % slots.size()], and only once item i - slots.size() has been
// delivered, so memory is bounded by the slots. Whichever worker finishes the next item in order
// delivers it itself, then every item ready after it (one deliverer at a time), so no item waits
// for another thread to wake: on two cores a hand-off to the calling thread cost a wake-up an
// item (docs/performance.md). The calling thread only waits. An item's exception (from compute
// or deliver) ends the run after every item before it has been delivered; wait() rethrows it.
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
class OrderedAhead {
 public:
  using Step = std::function<void(std::size_t item, Slot& slot)>;

  // Starts `threads` workers (at least one) over items [0, count).
  OrderedAhead(std::size_t count, std::span<Slot> slots, unsigned threads, Step compute,
               Step deliver)
      : count_(count),
        slots_(slots),
        states_(slots.size()),
        compute_(std::move(compute)),
        deliver_(std::move(deliver)) {
    for (unsigned t = 0; t < (threads > 0 ? threads : 1); ++t) {
      workers_.emplace_back([this] { work(); });
    }
  }
  ~OrderedAhead() { stop(); }  // the workers finish their item and are joined
  OrderedAhead(const OrderedAhead&) = delete;
  OrderedAhead& operator=(const OrderedAhead&) = delete;

  // Waits until every item is delivered, or rethrows the first failure in item order, after
  // which nothing more is delivered.
  void wait() {
    {
      std::unique_lock lock(mutex_);
      ended_.wait(lock, [&] { return failure_ || delivered_ == count_; });
    }
    stop();
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  struct State {
    std::exception_ptr error;
    bool ready = false;  // under mutex_: the slot (or error) holds its item
  };

  void stop() {
    {
      const std::lock_guard lock(mutex_);
      stopped_ = true;
    }
    freed_.notify_all();
    workers_.clear();  // joins
  }

  void work() {
    for (;;) {
      std::size_t i = 0;
      {
        std::unique_lock lock(mutex_);
        freed_.wait(lock, [&] {
          return stopped_ || next_ >= count_ || next_ < delivered_ + slots_.size();
        });
        if (stopped_ || next_ >= count_) return;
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
        if (delivering_ || i != delivered_ || stopped_) continue;  // its deliverer takes it
        delivering_ = true;
      }
      deliverReady();
    }
  }

  // On the worker that holds the deliverer's role: delivers each item ready from delivered_ on,
  // in order; gives the role up at the first item not ready.
  void deliverReady() {
    for (;;) {
      std::size_t i = 0;
      {
        const std::lock_guard lock(mutex_);
        i = delivered_;
        if (i >= count_ || !states_[i % states_.size()].ready || stopped_) {
          delivering_ = false;
          return;
        }
      }
      State& state = states_[i % states_.size()];
      std::exception_ptr failure = state.error;
      if (!failure) {
        try {
          deliver_(i, slots_[i % slots_.size()]);  // delivered_ changes only on this thread now
        } catch (...) {
          failure = std::current_exception();
        }
      }
      bool ended = false;
      {
        const std::lock_guard lock(mutex_);
        if (failure) {
          failure_ = failure;
          stopped_ = true;
          delivering_ = false;
        } else {
          state.ready = false;
          ++delivered_;
        }
        ended = failure || delivered_ == count_;
      }
      if (ended) {
        ended_.notify_all();
        freed_.notify_all();
        return;
      }
      freed_.notify_one();  // a worker may be waiting for the slot
    }
  }

  std::size_t count_;
  std::span<Slot> slots_;
  std::vector<State> states_;
  Step compute_;
  Step deliver_;
  std::mutex mutex_;
  std::condition_variable freed_;  // a slot freed, or the run stopped: for the workers
  std::condition_variable ended_;  // every item delivered, or a failure: for the caller
  std::size_t next_ = 0;           // the next item a worker takes
  std::size_t delivered_ = 0;      // the items delivered
  bool delivering_ = false;        // a worker holds the deliverer's role
  bool stopped_ = false;
  std::exception_ptr failure_;         // under mutex_ until the workers are joined
  std::vector<std::jthread> workers_;  // last: joined before the rest is destroyed
};

}  // namespace facemote
