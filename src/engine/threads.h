// The worker threads of the coloured and the domain kernels: a barrier that spins briefly and
// then sleeps, a pool of workers that live as long as the thread that started them, one way to
// run a sweep loop on several threads, and the guard that moves a stalled solve to one thread.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <thread>
#include <type_traits>
#include <vector>

namespace qs::detail {

// How a thread waits for another (a barrier, the next run of the pool). A colour or a domain
// sweep takes microseconds, so a short spin catches the usual wait. Past it the waiting thread
// yields its core, for at most yield_before_sleep, and then sleeps (std::atomic wait: a futex on
// Linux) until woken, so that a worker that waits long (between two solves, or for a thread that
// lost its core on a busy machine) stops taking processor time from the others. Sleeping at once
// after the spin is avoided: on a loaded machine the woken thread comes back late, arrives late at
// the next barrier, and the others spin out and sleep too, so that every barrier pays a wake-up.
constexpr int spins_before_yield = 200;
constexpr std::chrono::microseconds yield_before_sleep{1000};

// Tells the core that this is a spin-wait loop (cheaper for a sibling hyper-thread).
inline void relax_core() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Waits until `value` differs from `old`: spins, then yields, then sleeps on it. Returns the time
// it waited past the spin (zero when the spin saw the change), which reads no clock on the spin.
template <class T>
std::chrono::steady_clock::duration wait_for_change(const std::atomic<T>& value, T old) {
  for (int spin = 0; spin < spins_before_yield; ++spin) {
    if (value.load(std::memory_order_acquire) != old) return {};
    relax_core();
  }
  const auto start = std::chrono::steady_clock::now();
  for (int k = 1; value.load(std::memory_order_acquire) == old; ++k) {
    std::this_thread::yield();
    if (k % 16 == 0 && std::chrono::steady_clock::now() - start > yield_before_sleep) {
      while (value.load(std::memory_order_acquire) == old)
        value.wait(old, std::memory_order_acquire);
      break;
    }
  }
  return std::chrono::steady_clock::now() - start;
}

// Waits until `value` reaches at least `target` (wait_for_change); returns the time waited past
// the spins.
inline std::chrono::steady_clock::duration wait_for_count(const std::atomic<int>& value,
                                                          int target) {
  std::chrono::steady_clock::duration waited{};
  for (int v = value.load(std::memory_order_acquire); v < target;
       v = value.load(std::memory_order_acquire)) {
    waited += wait_for_change(value, v);
  }
  return waited;
}

// A sense-reversing barrier for `count` threads. arrive_and_wait returns the time this thread
// waited past the spin (wait_for_change; zero for the last to arrive).
class Barrier {
 public:
  explicit Barrier(int count) : count_(count) {}
  std::chrono::steady_clock::duration arrive_and_wait() {
    const unsigned phase = phase_.load(std::memory_order_relaxed);
    if (waiting_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_) {
      waiting_.store(0, std::memory_order_relaxed);
      phase_.store(phase + 1, std::memory_order_release);
      phase_.notify_all();
      return {};
    }
    return wait_for_change(phase_, phase);
  }

 private:
  const int count_;
  std::atomic<int> waiting_{0};
  std::atomic<unsigned> phase_{0};
};

// Worker threads that wait for work between solves instead of being started for each one. Each
// thread that solves has its own pool (worker_pool()), so concurrent Worlds (a study's jobs)
// never share workers; the workers end with that thread.
class WorkerPool {
 public:
  WorkerPool() = default;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  ~WorkerPool();

  // Calls task(context, t) for t = 0 .. workers - 1, t = 0 on the calling thread, and returns
  // when all have returned.
  void run(int workers, void (*task)(void*, int), void* context);

 private:
  void work(int index, unsigned ticket);

  std::vector<std::thread> threads_;  // worker t is threads_[t - 1]
  // The current run: a counter times ticket_workers plus its number of workers (0: stop). One
  // word, so that a worker reads which run it is and whether it takes part in one load.
  std::atomic<unsigned> ticket_{0};
  std::atomic<int> pending_{0};  // workers of the current run still busy (thread 0 not counted)
  // Read only by the workers of the current run, after they read ticket_.
  void (*task_)(void*, int) = nullptr;
  void* context_ = nullptr;
};

// The calling thread's pool.
WorkerPool& worker_pool();

// Runs body(thread, barrier) for thread = 0 .. workers - 1 on the calling thread's pool, all
// sharing one barrier (nullptr when workers is 1), and returns what thread 0's body returned.
template <class Body>
auto run_on_threads(int workers, Body&& body) {
  using Result = std::invoke_result_t<Body&, int, Barrier*>;
  if (workers <= 1) return body(0, static_cast<Barrier*>(nullptr));
  struct Context {
    std::remove_reference_t<Body>* body;
    Barrier barrier;
    std::optional<Result> result;
  } context{&body, Barrier(workers), std::nullopt};
  worker_pool().run(
      workers,
      [](void* c, int thread) {
        Context& ctx = *static_cast<Context*>(c);
        if (thread == 0) {
          ctx.result.emplace((*ctx.body)(0, &ctx.barrier));
        } else {
          (*ctx.body)(thread, &ctx.barrier);
        }
      },
      &context);
  return *std::move(context.result);
}

// The guard of a threaded solve against a busy machine (kernel_coloured.cpp, kernel_domains.cpp).
// On a busy machine a worker that loses its core holds up every barrier of every sweep. When
// thread 0 has spent more than stall_fraction of a solve's first stall_sweeps sweeps or more, and
// of at least stall_min_time, waiting at the barriers past their spin, the solve goes on on
// thread 0 alone, and so do the calling thread's next serial_solves solves before threads are
// tried again. Any thread count gives the same bits in both kernels, so the guard changes the
// wall time only. The minimum time keeps one late wake-up of a worker on an idle machine from
// counting as a stall; a busy machine costs a timeslice (milliseconds) a barrier, so it still
// trips the guard within a few sweeps (measured in docs/decisions/0013-performance-levers.md).
//
// The protocol, the same in both kernels: before sweep s thread 0 may write s into
// `serial_after`; every worker reads it after the last barrier of sweep s, which makes the write
// visible to all, so they all see it at the same sweep; then the other workers return (their
// result is not used) and thread 0 goes on alone. A worker that reads it early sees a later sweep
// than its own.
constexpr int stall_sweeps = 4;
constexpr double stall_fraction = 0.5;
constexpr int serial_solves = 32;
constexpr std::chrono::milliseconds stall_min_time{5};

// Thread 0's measure of one threaded solve: its waits at the barriers past their spin against the
// time of the solve so far.
struct StallMeter {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::duration waited{};
  bool stalled(int sweeps_done) const;
  // Thread 0 of a threaded solve, before sweep `sweep`: writes it into `serial_after` when the
  // sweeps so far stalled and no earlier sweep was written (the protocol above).
  void send_home_if_stalled(std::atomic<int>& serial_after, int sweep) const {
    if (serial_after.load(std::memory_order_relaxed) == 0 && stalled(sweep - 1))
      serial_after.store(sweep, std::memory_order_relaxed);
  }
};

// The threads a solve that asks for `threads` gets: 1 while the guard holds the calling thread's
// solves on one thread (each call uses up one such solve).
int guarded_threads(int threads);
// Whether the workers leave after sweep `sweep`: read by every worker after the sweep's last
// barrier (the protocol above).
inline bool leaves_after(const std::atomic<int>& serial_after, int sweep) {
  const int after = serial_after.load(std::memory_order_relaxed);
  return after != 0 && after <= sweep;
}
// Called after a threaded solve whose workers left and whose thread 0 went on alone: counts it and
// holds the calling thread's next serial_solves solves on one thread.
void note_stall_fallback();
// Solves of the calling thread that the guard moved to one thread.
std::uint64_t stall_fallbacks();
// Tests: with sweep > 0, every threaded solve of the calling thread that is not done after
// `sweep` sweeps falls back one sweep later (and the next solves are not held on one thread); with
// sweep < 0 none falls back; 0 restores the measurement.
void force_stall_fallback(int sweep);

}  // namespace qs::detail
