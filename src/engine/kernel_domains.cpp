// The `domains` kernel: domain-wise Gauss-Seidel (docs/model.md section 8). The rows, in memory
// (pair-key) order, are cut into `domains` runs (colouring.h, DomainPlan). A sweep visits, each
// list in a fresh random order of its colours, every domain's shallow rows, then every domain's
// deep rows, then the boundary rows (on one thread in this order). Rows of two different lists
// conflict (share a movable body) only within one domain or between a shallow and the boundary
// list, so on several threads the domains are swept at once, each worker its domains' shallow
// then deep rows; thread 0 sweeps the boundary rows once every worker has signalled that its
// shallow rows are done, and one barrier ends the sweep. Each list draws its order from its own
// generator, seeded from State::rng at the start of the solve, and the eq. (14) sums are added
// list by list in a fixed order, so the result depends on `domains` but not on the number of
// threads.
#include <algorithm>
#include <atomic>

#include "colouring.h"
#include "threads.h"

namespace qs::detail {
namespace {

// One sweep of one list: its colours in a fresh random order, each colour's rows in memory order.
template <bool kRolling, bool kCorrection>
void sweep_list(Workspace& ws, const std::vector<std::uint32_t>& begin,
                std::vector<std::uint32_t>& colour_order, Rng& rng, double friction, double omega,
                SweepSums& sums) {
  const std::size_t colours = begin.size() - 1;
  if (colours == 0) return;
  colour_order.resize(colours);
  for (std::size_t c = 0; c < colours; ++c)
    colour_order[c] = static_cast<std::uint32_t>(c);
  shuffle(colour_order, rng);
  FastRow* rows = ws.rows.data();
  RollingRow* roll = kRolling ? ws.rolling.data() : nullptr;
  FastBody* body = ws.bodies.data();
  for (const std::uint32_t c : colour_order) {
    for (std::uint32_t k = begin[c]; k < begin[c + 1]; ++k)
      visit<kRolling, kCorrection>(rows[k], kRolling ? roll + k : nullptr, body, friction, omega,
                                   sums);
  }
}

// The sweep loop of one worker: the domains d = thread, thread + workers, ..., and on thread 0
// the boundary. Each list's generator is drawn only by the worker that sweeps it, and the
// barriers order those draws, so thread 0 can take every domain over after any sweep: the stall
// guard (threads.h) may send the other workers home then, before they read the sweep's sums,
// which thread 0 alone may then overwrite. Thread 0 sets `alone_out` when it goes on by itself.
// `shallow_done` counts the workers' (thread 0 aside) shallow lists finished in this solve, one
// per worker and sweep.
template <bool kRolling, bool kCorrection>
SolveResult run_domains(Workspace& ws, DomainPlan& plan, const SolverSettings& settings,
                        double friction, int workers, int thread, Barrier* barrier,
                        std::atomic<int>& serial_after, std::atomic<int>& shallow_done,
                        bool& alone_out) {
  const std::size_t lists = plan.begin.size();
  const std::size_t domains = (lists - 1) / 2;
  std::vector<std::uint32_t> colour_order;
  SolveResult result;
  StallMeter meter;
  auto sweep_lists = [&](std::size_t first, SweepSums* sums) {
    for (std::size_t d = static_cast<std::size_t>(thread); d < domains;
         d += static_cast<std::size_t>(workers)) {
      SweepSums s;
      sweep_list<kRolling, kCorrection>(ws, plan.begin[first + d], colour_order,
                                        plan.rng[first + d], friction, settings.relaxation, s);
      sums[first + d] = s;
    }
  };
  for (int sweep = 1; sweep <= settings.max_sweeps; ++sweep) {
    const bool measure = thread == 0 && barrier != nullptr;
    if (measure) meter.send_home_if_stalled(serial_after, sweep);
    SweepSums* sums = plan.sums.data() + static_cast<std::size_t>(sweep % 2) * lists;
    sweep_lists(0, sums);
    if (barrier != nullptr && thread != 0) {
      shallow_done.fetch_add(1, std::memory_order_release);
      shallow_done.notify_one();
    }
    sweep_lists(domains, sums);
    if (thread == 0) {
      if (barrier != nullptr) {
        const auto slow_wait = wait_for_count(shallow_done, sweep * (workers - 1));
        if (measure) meter.waited += slow_wait;
      }
      SweepSums s;
      sweep_list<kRolling, kCorrection>(ws, plan.begin[lists - 1], colour_order,
                                        plan.rng[lists - 1], friction, settings.relaxation, s);
      sums[lists - 1] = s;
    }
    if (barrier != nullptr) {
      const auto slow_wait = barrier->arrive_and_wait();
      if (measure) meter.waited += slow_wait;
    }
    const bool leave = barrier != nullptr && leaves_after(serial_after, sweep);
    if (leave && thread != 0) return result;
    if (converged(settings, sweep, total_of(std::span<const SweepSums>(sums, lists)), result)) {
      return result;
    }
    if (leave) {
      workers = 1;
      barrier = nullptr;
      alone_out = true;
    }
  }
  result.hit_cap = true;
  return result;
}

}  // namespace

SolveResult solve_rows_domains(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                               const SolverSettings& settings, double friction, bool rolling,
                               Rng& rng) {
  if (rows.empty()) return {};
  Workspace& ws = workspace();
  DomainPlan& plan = domain_workspace();
  plan_domains(rows, velocity.size() - 1, std::max(1, settings.domains), rng, plan);
  const int workers =
      guarded_threads(std::clamp(settings.threads, 1, static_cast<int>(plan.begin.size() - 1) / 2));
  std::atomic<int> serial_after{0};
  std::atomic<int> shallow_done{0};
  bool alone = false;
  const SolveResult result =
      solve_packed(rows, velocity, plan.map, settings, rolling, ws, [&]<bool kR, bool kC>() {
        return run_on_threads(workers, [&](int thread, Barrier* barrier) {
          return run_domains<kR, kC>(ws, plan, settings, friction, workers, thread, barrier,
                                     serial_after, shallow_done, alone);
        });
      });
  if (alone) note_stall_fallback();
  return result;
}

}  // namespace qs::detail
