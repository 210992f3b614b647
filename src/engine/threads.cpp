// The worker pool and the stall guard of src/engine/threads.h.
#include "threads.h"

namespace qs::detail {
namespace {

constexpr unsigned ticket_workers = 1024;  // more than the largest thread count (256)

thread_local std::uint64_t fallbacks = 0;    // stall_fallbacks()
thread_local int serial_solves_left = 0;     // solves still held on one thread by the guard
thread_local int forced_fallback_sweep = 0;  // force_stall_fallback()

}  // namespace

WorkerPool::~WorkerPool() {
  const unsigned ticket = ticket_.load(std::memory_order_relaxed);
  ticket_.store((ticket / ticket_workers + 1) * ticket_workers, std::memory_order_release);
  ticket_.notify_all();
  for (std::thread& t : threads_)
    t.join();
}

void WorkerPool::work(int index, unsigned ticket) {
  while (true) {
    wait_for_change(ticket_, ticket);
    ticket = ticket_.load(std::memory_order_acquire);
    const int workers = static_cast<int>(ticket % ticket_workers);
    if (workers == 0) return;
    if (index >= workers) continue;
    // The owner waits for this worker before it starts another run: task_ and context_ hold.
    task_(context_, index);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

void WorkerPool::run(int workers, void (*task)(void*, int), void* context) {
  // Only the owning thread changes ticket_, so a new worker starts from its value.
  const unsigned ticket = ticket_.load(std::memory_order_relaxed);
  while (static_cast<int>(threads_.size()) < workers - 1) {
    const int index = static_cast<int>(threads_.size()) + 1;
    threads_.emplace_back([this, index, ticket] { work(index, ticket); });
  }
  task_ = task;
  context_ = context;
  pending_.store(workers - 1, std::memory_order_relaxed);
  ticket_.store((ticket / ticket_workers + 1) * ticket_workers + static_cast<unsigned>(workers),
                std::memory_order_release);
  ticket_.notify_all();
  task(context, 0);
  for (int left = pending_.load(std::memory_order_acquire); left != 0;
       left = pending_.load(std::memory_order_acquire)) {
    wait_for_change(pending_, left);
  }
}

WorkerPool& worker_pool() {
  thread_local WorkerPool pool;
  return pool;
}

bool StallMeter::stalled(int sweeps_done) const {
  if (forced_fallback_sweep < 0) return false;
  if (forced_fallback_sweep > 0) return sweeps_done >= forced_fallback_sweep;
  if (sweeps_done < stall_sweeps) return false;
  const auto total = std::chrono::steady_clock::now() - start;
  if (total < stall_min_time) return false;
  return waited > stall_fraction * total;
}

int guarded_threads(int threads) {
  if (threads > 1 && serial_solves_left > 0) {
    --serial_solves_left;
    return 1;
  }
  return threads;
}

void note_stall_fallback() {
  ++fallbacks;
  if (forced_fallback_sweep == 0) serial_solves_left = serial_solves;
}

std::uint64_t stall_fallbacks() {
  return fallbacks;
}

void force_stall_fallback(int sweep) {
  forced_fallback_sweep = sweep;
  serial_solves_left = 0;
}

}  // namespace qs::detail
