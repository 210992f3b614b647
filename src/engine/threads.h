// The worker threads of the coloured and the domain kernels: a barrier, and one way to run a
// sweep loop on several threads.
#pragma once

#include <atomic>
#include <thread>
#include <vector>

namespace qs::detail {

// A sense-reversing barrier that spins briefly, then yields (the cores may be shared).
class SpinBarrier {
 public:
  explicit SpinBarrier(int count) : count_(count) {}
  void arrive_and_wait() {
    const int phase = phase_.load(std::memory_order_relaxed);
    if (waiting_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_) {
      waiting_.store(0, std::memory_order_relaxed);
      phase_.store(phase + 1, std::memory_order_release);
      return;
    }
    for (int spin = 0; phase_.load(std::memory_order_acquire) == phase; ++spin) {
      if (spin > 2000) std::this_thread::yield();
    }
  }

 private:
  const int count_;
  std::atomic<int> waiting_{0};
  std::atomic<int> phase_{0};
};

// Runs body(thread, barrier) for thread = 0 .. workers - 1, thread 0 on the calling thread and
// the others on threads of their own, all sharing one barrier (nullptr when workers is 1); joins
// them and returns what thread 0's body returned.
template <class Body>
auto run_on_threads(int workers, Body&& body) {
  if (workers <= 1) return body(0, static_cast<SpinBarrier*>(nullptr));
  SpinBarrier barrier(workers);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int t = 1; t < workers; ++t)
    pool.emplace_back([&body, &barrier, t] { body(t, &barrier); });
  const auto result = body(0, &barrier);
  for (std::thread& w : pool)
    w.join();
  return result;
}

}  // namespace qs::detail
