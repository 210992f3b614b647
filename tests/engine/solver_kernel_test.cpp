// The optimised solver kernels against the scalar reference (SolverSettings::kernel), and the
// coloured kernel's independence of the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "engine/coloured.h"
#include "engine/colouring.h"
#include "engine/fast_rows.h"
#include "engine/threads.h"
#include "qs/diagnostics.h"
#include "scenes.h"

namespace qs {
namespace {

// A 240-disc pile, periodic in x (no frictional side walls, whose share of the load statics leaves
// open), with friction, rolling friction and cohesion, settled with the reference kernel.
World settled_pile(std::uint64_t seed) {
  WorldDef def;
  def.solver.dt = 0.01;
  def.solver.tolerance = 1e-4;
  def.solver.min_sweeps = 1;
  def.solver.seed = seed;
  def.solver.kernel = SolverKernel::reference;
  def.material.friction = 0.3;
  def.material.rolling_friction = 0.05;
  def.material.cohesion_force = 0.2;
  def.material.cohesion_range = 0.02;
  def.periodic_x = true;
  def.x_max = 13.0;
  World world(def);
  test::fill_box(world, 240, 13.0, seed, 0.4, 0.6, false);
  for (int s = 0; s < 1000; ++s)
    world.step();
  return world;
}

double max_position_difference(const World& a, const World& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.model().disc_count(); ++i)
    d = std::max(d, length(a.state().position[i] - b.state().position[i]));
  return d;
}

double max_velocity_difference(const World& a, const World& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.model().disc_count(); ++i) {
    d = std::max(d, length(a.state().velocity[i] - b.state().velocity[i]));
    d = std::max(d, std::abs(a.state().angular_velocity[i] - b.state().angular_velocity[i]) * 0.5);
  }
  return d;
}

// With omega = 1 the fast kernel draws the same permutations and performs the same floating-point
// operations as the reference, so it follows the same trajectory; only the sign of a zero force
// can differ. Stated tolerance: 1e-12 (length) after 200 steps of a settling pile.
TEST(SolverKernel, FastFollowsTheReferenceTrajectory) {
  WorldDef def;
  def.solver.dt = 0.01;
  def.solver.tolerance = 1e-4;
  def.solver.min_sweeps = 1;
  def.material.rolling_friction = 0.05;
  def.material.cohesion_force = 0.2;
  def.material.cohesion_range = 0.02;
  def.solver.kernel = SolverKernel::reference;
  World reference(def);
  test::fill_box(reference, 300, 15.0, 3);
  World fast = reference;
  fast.mutable_def().solver.kernel = SolverKernel::fast;
  for (int s = 0; s < 200; ++s) {
    reference.step();
    fast.step();
    ASSERT_EQ(reference.last_stats().sweeps, fast.last_stats().sweeps) << "step " << s;
  }
  EXPECT_LT(max_position_difference(reference, fast), 1e-12);
  EXPECT_LT(max_velocity_difference(reference, fast), 1e-12);
}

// The default kernel, `automatic`, is `colored` exactly for frictional discs without cohesion and
// without rolling friction, and `fast` as soon as either is on, however small; a named kernel is
// kept whatever the material (docs/decisions/0014-automatic-kernel.md).
TEST(SolverKernel, AutomaticIsColouredOnlyWithoutCohesionAndRollingFriction) {
  EXPECT_EQ(SolverSettings{}.kernel, SolverKernel::automatic);
  Material plain;
  plain.friction = 0.3;
  Material cohesive = plain;
  cohesive.cohesion_force = 1e-12;
  Material rolling = plain;
  rolling.rolling_friction = 1e-12;
  const SolverSettings automatic;
  EXPECT_EQ(kernel_in_use(automatic, plain), SolverKernel::colored);
  EXPECT_EQ(kernel_in_use(automatic, cohesive), SolverKernel::fast);
  EXPECT_EQ(kernel_in_use(automatic, rolling), SolverKernel::fast);
  for (SolverKernel named : {SolverKernel::reference, SolverKernel::fast, SolverKernel::colored,
                             SolverKernel::domains}) {
    SolverSettings s;
    s.kernel = named;
    for (const Material& m : {plain, cohesive, rolling})
      EXPECT_EQ(kernel_in_use(s, m), named);
  }
}

// ... and a world left at the default steps bit for bit as the kernel it stands for: 300 steps of
// a settling 200-disc box, once frictional only (as `colored`), once with cohesion and rolling
// friction (as `fast`).
TEST(SolverKernel, AutomaticStepsAsTheKernelItStandsFor) {
  for (const bool cohesive : {false, true}) {
    WorldDef def;
    def.solver.dt = 0.01;
    def.solver.min_sweeps = 1;
    def.material.friction = 0.3;
    if (cohesive) {
      def.material.rolling_friction = 0.05;
      def.material.cohesion_force = 0.2;
      def.material.cohesion_range = 0.02;
    }
    World automatic(def);
    test::fill_box(automatic, 200, 13.0, 7);
    World named = automatic;
    named.mutable_def().solver.kernel = cohesive ? SolverKernel::fast : SolverKernel::colored;
    World other = automatic;
    other.mutable_def().solver.kernel = cohesive ? SolverKernel::colored : SolverKernel::fast;
    for (int s = 0; s < 300; ++s) {
      automatic.step();
      named.step();
      other.step();
    }
    EXPECT_EQ(hash_state(automatic.state()), hash_state(named.state())) << "cohesive " << cohesive;
    // The other kernel follows another trajectory, so the comparison above can fail.
    EXPECT_NE(hash_state(automatic.state()), hash_state(other.state())) << "cohesive " << cohesive;
  }
}

// Different visiting orders (coloured, over-relaxed) reach the same solution of one step: from the
// same settled state, one step solved to eps = 1e-7 (at most 20000 sweeps; cohesion and rolling
// keep the residual from falling much lower) gives end-of-step velocities within 1e-5 (length /
// time, 1e-3 of g dt; measured 1.3e-6) and a floor force within 1e-4 of the reference's
// (measured 5e-6). This is the stated agreement tolerance of the kernels.
TEST(SolverKernel, AllKernelsSolveOneStepToTheSameAnswer) {
  const World pile = settled_pile(5);
  auto one_step = [&](SolverKernel kernel, double omega, int threads, int anderson) {
    World w = pile;
    w.mutable_def().solver.kernel = kernel;
    w.mutable_def().solver.relaxation = omega;
    w.mutable_def().solver.threads = threads;
    w.mutable_def().solver.anderson = anderson;
    w.mutable_def().solver.tolerance = 1e-7;
    w.mutable_def().solver.max_sweeps = 20000;
    w.step();
    return w;
  };
  const World reference = one_step(SolverKernel::reference, 1.0, 1, 0);
  const double floor_reference = reference.wall_loads()[0].force.y;
  struct Case {
    SolverKernel kernel;
    double omega;
    int threads;
    int anderson;
  };
  for (const Case c :
       {Case{SolverKernel::fast, 1.0, 1, 0}, Case{SolverKernel::fast, 1.5, 1, 0},
        Case{SolverKernel::colored, 1.0, 1, 0}, Case{SolverKernel::colored, 1.5, 2, 0},
        Case{SolverKernel::colored, 1.0, 1, 3}, Case{SolverKernel::colored, 1.0, 1, 8},
        Case{SolverKernel::domains, 1.0, 1, 0}, Case{SolverKernel::domains, 1.0, 2, 0}}) {
    const World w = one_step(c.kernel, c.omega, c.threads, c.anderson);
    SCOPED_TRACE(testing::Message()
                 << "kernel " << static_cast<int>(c.kernel) << " omega " << c.omega << " threads "
                 << c.threads << " anderson " << c.anderson);
    EXPECT_LT(max_velocity_difference(reference, w), 1e-5);
    EXPECT_NEAR(w.wall_loads()[0].force.y / floor_reference, 1.0, 1e-4);
  }
}

// Every faster kernel keeps the physics of a settling pile: the floor of a periodic pile carries
// its weight within 1e-3 and the overlap stays below the documented 1 % of the mean radius (the
// test of pile_test.cpp, which runs the default kernel).
struct PileCase {
  SolverKernel kernel;
  int anderson;
  int threads;
};

class KernelPile : public testing::TestWithParam<PileCase> {};

TEST_P(KernelPile, SettlesOntoItsWeight) {
  SolverSettings s;
  s.kernel = GetParam().kernel;
  s.anderson = GetParam().anderson;
  s.threads = GetParam().threads;
  const World world = test::settled_periodic_pile(s);
  const double weight = test::total_weight(world);
  EXPECT_NEAR(-world.wall_loads()[0].force.y / weight, 1.0, 1e-3);
  EXPECT_LT(max_overlap(world.model(), world.state()), 0.01 * 0.5);
}

// Named by their parameters (colored_anderson0_threads1, ...), the same in every build: CTest's
// names, and tests/CMakeLists.txt's filter of the threaded tests, read them.
INSTANTIATE_TEST_SUITE_P(Kernels, KernelPile,
                         testing::Values(PileCase{SolverKernel::colored, 0, 1},
                                         PileCase{SolverKernel::colored, 3, 1},
                                         PileCase{SolverKernel::domains, 0, 2}),
                         [](const testing::TestParamInfo<PileCase>& param_info) {
                           const PileCase& c = param_info.param;
                           return std::string(solver_kernel_names[static_cast<int>(c.kernel)]) +
                                  "_anderson" + std::to_string(c.anderson) + "_threads" +
                                  std::to_string(c.threads);
                         });

// Anderson mixing (an option, docs/theory.md section 4.1, docs/decisions/0008) cuts the sweeps
// to the same tolerance on a pile still settling. A 600-disc pile, about 30 layers, in a
// frictional box, settled (at eps = 1e-4 its warm-started steps then need only a few sweeps);
// then 20 steps at eps = 1e-5: the mixed solves take at most half the sweeps of plain coloured
// NSGS (measured 631 against 2599, 0.24) and end within 1e-3 (length / time; measured 1.6e-4)
// of them.
TEST(SolverKernel, AndersonMixingCutsTheSweeps) {
  WorldDef def;
  def.solver.dt = 0.01;
  def.solver.tolerance = 1e-4;
  def.solver.min_sweeps = 1;
  def.material.friction = 0.3;
  World pile(def);
  test::fill_box(pile, 600, 20.0, 17, 0.4, 0.6);
  for (int s = 0; s < 1500; ++s)
    pile.step();
  auto run = [&](int anderson, long& sweeps) {
    World w = pile;
    w.mutable_def().solver.kernel = SolverKernel::colored;
    w.mutable_def().solver.anderson = anderson;
    w.mutable_def().solver.tolerance = 1e-5;
    sweeps = 0;
    for (int s = 0; s < 20; ++s) {
      w.step();
      sweeps += w.last_stats().sweeps;
      EXPECT_FALSE(w.last_stats().hit_cap);
    }
    return w;
  };
  long plain = 0, mixed = 0;
  const World a = run(0, plain);
  const World b = run(3, mixed);
  EXPECT_LE(static_cast<double>(mixed), 0.5 * static_cast<double>(plain))
      << "plain " << plain << " mixed " << mixed;
  EXPECT_LT(max_velocity_difference(a, b), 1e-3);
}

// The state hash after `steps` steps of `discs` cohesive discs with rolling friction falling into
// a box (seed `seed`), solved with `solver` (dt 0.01 is set here).
std::uint64_t hash_after_cohesive_fall(SolverSettings solver, std::uint64_t seed, int discs = 600,
                                       int steps = 300) {
  WorldDef def;
  solver.dt = 0.01;
  def.solver = solver;
  def.material.rolling_friction = 0.05;
  def.material.cohesion_force = 0.2;
  def.material.cohesion_range = 0.02;
  World world(def);
  test::fill_box(world, discs, 20.0, seed);
  for (int s = 0; s < steps; ++s)
    world.step();
  return hash_state(world.state());
}

// The coloured kernel on `threads` threads (over-relaxed, eps 1e-5): the state hash of the fall.
std::uint64_t coloured_fall(int threads) {
  SolverSettings s;
  s.tolerance = 1e-5;
  s.kernel = SolverKernel::colored;
  s.threads = threads;
  s.relaxation = 1.2;
  return hash_after_cohesive_fall(s, 11);
}

// Rows of one colour share no movable body, and the residual is summed per fixed block, so the
// coloured kernel gives the same bits for any number of threads. The stall guard is held off, so
// that every sweep of the threaded runs is threaded, however busy the machine.
TEST(SolverKernel, ColouredKernelIsBitIdenticalForAnyThreadCount) {
  const std::uint64_t one = coloured_fall(1);
  detail::force_stall_fallback(-1);
  const std::uint64_t two = coloured_fall(2);
  const std::uint64_t three = coloured_fall(3);
  detail::force_stall_fallback(0);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
}

// The coloured kernel's guard against a busy machine (src/engine/threads.h): a threaded solve
// that goes on on thread 0 alone after its second sweep, the other workers leaving, gives the
// bits of one thread; the fallback count says that the guard's path ran.
TEST(SolverKernel, ColouredKernelFallingBackToOneThreadKeepsTheBits) {
  const std::uint64_t one = coloured_fall(1);
  const std::uint64_t before = detail::stall_fallbacks();
  detail::force_stall_fallback(2);
  const std::uint64_t two = coloured_fall(2);
  const std::uint64_t three = coloured_fall(3);
  detail::force_stall_fallback(0);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
  EXPECT_GT(detail::stall_fallbacks(), before);
}

// The domain kernel with `domains` domains on `threads` threads (eps 1e-4): the state hash of the
// fall.
std::uint64_t domains_fall(int domains, int threads) {
  SolverSettings s;
  s.tolerance = 1e-4;
  s.kernel = SolverKernel::domains;
  s.domains = domains;
  s.threads = threads;
  return hash_after_cohesive_fall(s, 11);
}

// Domains share no movable body and the sums are added per domain in domain order: for a given
// number of domains, any thread count gives the same bits; another domain count another order.
// The stall guard is held off, as for the coloured kernel.
TEST(SolverKernel, DomainKernelIsBitIdenticalForAnyThreadCount) {
  detail::force_stall_fallback(-1);
  const std::uint64_t two = domains_fall(2, 1);
  EXPECT_EQ(two, domains_fall(2, 2));
  EXPECT_EQ(two, domains_fall(2, 3));
  const std::uint64_t three = domains_fall(3, 1);
  EXPECT_EQ(three, domains_fall(3, 2));
  EXPECT_EQ(three, domains_fall(3, 3));
  detail::force_stall_fallback(0);
  EXPECT_NE(two, three);
}

// The domain kernel's cuts balance the rows' estimated cost (colouring.cpp): a row that carries
// a force costs 9, an idle one (open, no force, not cohesive) 4. On a chain of 900 discs whose
// first 450 rows carry a force, two domains split the cost 4050 + 1800 = 5850 at 2925, that is
// after 325 loaded rows; with every row idle they split at 450. Each cut puts the one row
// between the two domains on the boundary list (the last), and the row on either side of it,
// which moves one of its discs, on its domain's shallow list (the first two); the rest of each
// domain is deep (the next two).
TEST(SolverKernel, DomainCutsBalanceTheEstimatedCostOfTheRows) {
  auto rows_of_a_chain = [](int loaded) {
    std::vector<ContactRow> rows(900);
    for (std::uint32_t k = 0; k < rows.size(); ++k) {
      ContactRow& r = rows[k];
      r.a = k;
      r.b = k + 1;
      r.n = Vec2{1.0, 0.0};
      r.wa = r.wb = r.ia = r.ib = 1.0;
      r.gap = 0.01;
      r.bias = 1.0;
      if (static_cast<int>(k) < loaded) r.rn = 1.0;
    }
    return rows;
  };
  auto sizes = [](const detail::DomainPlan& plan) {
    std::vector<std::uint32_t> size;
    for (const auto& begin : plan.begin)
      size.push_back(begin.back() - begin.front());
    return size;
  };
  Rng rng(5);
  detail::DomainPlan plan;
  const std::vector<ContactRow> half = rows_of_a_chain(450);
  detail::plan_domains(half, 901, 2, rng, plan);
  EXPECT_EQ(sizes(plan), (std::vector<std::uint32_t>{1, 1, 323, 574, 1}));
  const std::vector<ContactRow> idle = rows_of_a_chain(0);
  detail::plan_domains(idle, 901, 2, rng, plan);
  EXPECT_EQ(sizes(plan), (std::vector<std::uint32_t>{1, 1, 448, 449, 1}));
}

// The guard in the domain kernel: thread 0 taking every domain over after the second sweep gives
// the bits of one thread.
TEST(SolverKernel, DomainKernelFallingBackToOneThreadKeepsTheBits) {
  const std::uint64_t one = domains_fall(3, 1);
  const std::uint64_t before = detail::stall_fallbacks();
  detail::force_stall_fallback(2);
  const std::uint64_t two = domains_fall(3, 2);
  const std::uint64_t three = domains_fall(3, 3);
  detail::force_stall_fallback(0);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
  EXPECT_GT(detail::stall_fallbacks(), before);
}

// The guard's measure (src/engine/threads.h): a solve is stalled when thread 0 waited past the
// spin for more than half of it, after at least stall_sweeps sweeps and stall_min_time. 1.9 ms
// of waiting in a solve of 2 ms (one late wake-up of a worker) is not a stall, however large its
// share; the same share of a long solve is; a long solve that waited a
// quarter of its time is not; nor is one of fewer sweeps than stall_sweeps.
TEST(SolverKernel, StallGuardNeedsHalfOfTheSolveAndItsMinimumTime) {
  using namespace std::chrono;
  const auto now = steady_clock::now();
  detail::StallMeter brief;
  brief.start = now - milliseconds(2);
  brief.waited = microseconds(1900);
  EXPECT_FALSE(brief.stalled(10));
  detail::StallMeter long_stall;
  long_stall.start = now - seconds(1);
  long_stall.waited = milliseconds(900);
  EXPECT_TRUE(long_stall.stalled(10));
  EXPECT_FALSE(long_stall.stalled(detail::stall_sweeps - 1));
  detail::StallMeter long_busy;
  long_busy.start = now - seconds(1);
  long_busy.waited = milliseconds(250);
  EXPECT_FALSE(long_busy.stalled(10));
}

// With Anderson mixing the solve runs on one thread whatever `threads` says: same bits.
TEST(SolverKernel, AndersonMixingIgnoresTheThreadCount) {
  auto run = [](int threads) {
    SolverSettings s;
    s.tolerance = 1e-5;
    s.kernel = SolverKernel::colored;
    s.anderson = 3;
    s.threads = threads;
    return hash_after_cohesive_fall(s, 13);
  };
  EXPECT_EQ(run(1), run(2));
}

// Busy threads, one per core, for as long as the object lives: another job loading the machine.
// Each computes for a millisecond and sleeps for one, so that the kernels' workers are
// descheduled at ever other moments without the test taking minutes (a worker that waits at the
// barrier behind a thread that computes without pause waits a whole time slice, every sweep).
class CoreLoad {
 public:
  CoreLoad() {
    const unsigned cores = std::max(2u, std::thread::hardware_concurrency());
    for (unsigned c = 0; c < cores; ++c) {
      threads_.emplace_back([this] {
        std::uint64_t x = 1;
        while (!stop_.load(std::memory_order_relaxed)) {
          const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
          while (std::chrono::steady_clock::now() < until)
            x = x * 6364136223846793005ULL + 1442695040888963407ULL;
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        sink_.fetch_add(x, std::memory_order_relaxed);
      });
    }
  }
  ~CoreLoad() {
    stop_ = true;
    for (std::thread& t : threads_)
      t.join();
  }
  CoreLoad(const CoreLoad&) = delete;
  CoreLoad& operator=(const CoreLoad&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sink_{0};
  std::vector<std::thread> threads_;
};

// While every core is busy with other work (workers descheduled at any moment, in any order), the
// threaded kernels still give the bits of one thread, for 1 to 4 threads: with the stall guard
// held off (every sweep threaded) and with it on (solves moving to one thread as the load
// decides).
TEST(SolverKernel, ThreadedKernelsAreBitIdenticalForOneToFourThreadsUnderLoad) {
  auto run = [](SolverKernel kernel, int threads) {
    SolverSettings s;
    s.tolerance = 1e-4;
    s.kernel = kernel;
    s.threads = threads;
    s.domains = 3;
    return hash_after_cohesive_fall(s, 17, 100, 60);
  };
  for (const int guard : {-1, 0}) {
    detail::force_stall_fallback(guard);
    for (const SolverKernel kernel : {SolverKernel::colored, SolverKernel::domains}) {
      const std::uint64_t alone = run(kernel, 1);
      const CoreLoad load;
      for (int threads = 1; threads <= 4; ++threads)
        EXPECT_EQ(alone, run(kernel, threads)) << "kernel " << static_cast<int>(kernel) << ", "
                                               << threads << " threads, guard " << guard;
    }
  }
  detail::force_stall_fallback(0);
}

// Warm starts carry forces, not impulses (eq. 13: v = v_free + dt w R_prev), so they stay exact
// when the time step changes, as the experiments' adaptive step (docs/experiments.md eq. E5)
// makes it do every step. On a settled pile at rest, with the default kernel and tolerance, the
// step after dt falls from 0.01 to 0.0025 needs no more sweeps than a step at the old dt
// (measured 1 and 1). The other side: a warm start that carried the last step's impulses R dt_old
// as if they were R dt_new (the stored forces times 4) needs thousands (measured 2952), a cold
// start (forces cleared) as many (2417). (At eps = 1e-8 a change of dt does cost sweeps: the
// force that closes a residual gap g in one step, m g / dt^2, changes with dt.)
TEST(SolverKernel, WarmStartSurvivesATimeStepChange) {
  const World pile = test::settled_periodic_pile(SolverSettings{});
  auto sweeps_of_one_step = [&](double dt, double scale) {
    World w = pile;
    w.mutable_def().solver.dt = dt;
    w.mutable_def().solver.tolerance = 1e-4;
    for (ContactMemory& c : w.mutable_state().contacts) {
      c.normal_force *= scale;
      c.tangential_force *= scale;
      c.rolling_torque *= scale;
    }
    w.step();
    EXPECT_FALSE(w.last_stats().hit_cap);
    return w.last_stats().sweeps;
  };
  const int same = sweeps_of_one_step(0.01, 1.0);
  const int changed = sweeps_of_one_step(0.0025, 1.0);
  const int impulses = sweeps_of_one_step(0.0025, 4.0);
  const int cold = sweeps_of_one_step(0.0025, 0.0);
  EXPECT_LE(changed, same + 2) << "same dt " << same << ", dt / 4 " << changed;
  EXPECT_GE(impulses, 20 * changed) << "forces " << changed << ", impulses " << impulses;
  EXPECT_GE(cold, 20 * changed) << "warm " << changed << ", cold " << cold;
}

// The packed buffers of a solve are given back above 8 MiB (they would lie idle through the
// contact memory's update, the step's peak) and kept below, for the next step.
TEST(SolverKernel, LargePackedBuffersAreGivenBackAfterTheSolve) {
  detail::Workspace ws;
  const std::size_t limit = detail::release_above;
  EXPECT_EQ(limit, std::size_t{8} << 20);  // the 8 MiB that docs/reliability.md states
  ws.rows.reserve(limit / sizeof(detail::FastRow) + 1);
  ws.bodies.reserve(limit / sizeof(detail::FastBody));
  ws.order.reserve(limit);  // the colouring's: not a packed buffer
  detail::release_large(ws);
  EXPECT_EQ(ws.rows.capacity(), 0u);
  EXPECT_GE(ws.bodies.capacity(), limit / sizeof(detail::FastBody));  // exactly 8 MiB: kept
  EXPECT_GE(ws.order.capacity(), limit);
  ws.rolling.reserve(limit / sizeof(detail::RollingRow) + 1);
  ws.bodies.reserve(limit / sizeof(detail::FastBody) + 1);
  detail::release_large(ws);
  EXPECT_EQ(ws.rolling.capacity(), 0u);
  EXPECT_EQ(ws.bodies.capacity(), 0u);
}

}  // namespace
}  // namespace qs
