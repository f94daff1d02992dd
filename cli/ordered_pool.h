#pragma once
// A small pool of worker threads whose results come back in the order their tasks were
// submitted: the FAP sink formats, hashes and writes outputs on every core while its manifest
// and batches stay in the order the backend handed the outputs over.
//
//   OrderedPool<Written> pool(threads);
//   pool.submit([=] { return format(job); });          // runs on a worker
//   while (std::optional<Written> w = pool.takeReady()) land(*w);  // in submission order
//
// The caller bounds memory: it takes the oldest result (take()) before submitting more than it
// wants outstanding (more than kWakeAt, or the workers wait for take()). A task's exception
// comes back from take() in its place. With 0 threads a task runs inside submit(), so a run is
// exactly the single-threaded one.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace facemote::cli {

template <class Result>
class OrderedPool {
 public:
  explicit OrderedPool(unsigned threads) {
    for (unsigned t = 0; t < threads; ++t) workers_.emplace_back([this] { work(); });
  }
  // Tasks not started are dropped (their results destroyed unseen); running ones finish first.
  ~OrderedPool() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
      queue_.clear();
    }
    wake_.notify_all();
    workers_.clear();  // joins
  }
  OrderedPool(const OrderedPool&) = delete;
  OrderedPool& operator=(const OrderedPool&) = delete;

  void submit(std::function<Result()> task) {
    std::packaged_task<Result()> packaged(std::move(task));
    results_.push_back(packaged.get_future());
    if (workers_.empty()) {
      packaged();
      return;
    }
    bool wake = false;
    {
      const std::lock_guard lock(mutex_);
      queue_.push_back(std::move(packaged));
      wake = queue_.size() >= kWakeAt;
    }
    if (wake) wake_.notify_one();
  }
  // Tasks submitted whose results were not taken yet.
  std::size_t outstanding() const { return results_.size(); }
  // The oldest result, waiting for it; nothing when none is outstanding. Rethrows its task's
  // exception.
  std::optional<Result> take() {
    if (results_.empty()) return std::nullopt;
    if (!ready(results_.front())) wake_.notify_all();  // whatever is queued gets a worker now
    std::future<Result> oldest = std::move(results_.front());
    results_.pop_front();
    return oldest.get();
  }
  // The oldest result if it is ready, else nothing.
  std::optional<Result> takeReady() {
    if (results_.empty() || !ready(results_.front())) return std::nullopt;
    return take();
  }

 private:
  // A sleeping worker is woken when four tasks wait, not one: on two cores waking one for every
  // task cost a quarter of the run's system time (docs/performance.md, "End to end"). Tasks
  // below that wait for the next submit() or for a take() that needs them, so a caller that
  // lets fewer than kWakeAt be outstanding runs them one take() at a time.
  static constexpr std::size_t kWakeAt = 4;

  static bool ready(const std::future<Result>& result) {
    return result.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  }

  void work() {
    for (;;) {
      std::packaged_task<Result()> task;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();  // stores the result or the exception in its future
    }
  }

  std::deque<std::future<Result>> results_;  // submitted, in order; only the caller's thread
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<Result()>> queue_;  // submitted, not started
  bool stopping_ = false;
  std::vector<std::jthread> workers_;  // last: joined first, while the rest is alive
};

}  // namespace facemote::cli
