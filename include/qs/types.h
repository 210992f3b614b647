// The engine's plain types (docs/theory.md): what a World is built from (the defs), what is fixed
// while stepping (Model), what a bit-exact restart needs (State, with the per-pair ContactMemory),
// and what a step reports (StepStats). World (qs/world.h) holds them; qs/fields.h lists the saved
// fields once; qs/diagnostics.h has the free functions over them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <string_view>
#include <vector>

#include "qs/rng.h"
#include "qs/vec2.h"

namespace qs {

// How a disc moves.
enum class Motion : std::uint8_t {
  dynamic = 0,     // integrates forces and contact impulses
  prescribed = 1,  // moves with the velocity and angular velocity held in State; infinite mass
};

struct DiscDef {
  Vec2 position;                  // length
  double radius = 0.5;            // length, > 0
  double density = 1.0;           // mass per area (2D), > 0; mass = density * pi * r^2
  double angle = 0.0;             // rad
  Vec2 velocity;                  // length / time
  double angular_velocity = 0.0;  // rad / time
  Motion motion = Motion::dynamic;
  bool can_bond = true;  // false: contacts of this disc never carry a bond
};

enum class WallShape : std::uint8_t {
  half_plane = 0,  // everything on the side opposite to `normal` from `point` is solid
  segment = 1,     // a two-sided line segment from `point` to `end` (thickness 0)
};

struct WallDef {
  WallShape shape = WallShape::half_plane;
  Vec2 point;             // a point on the wall surface (length); the segment's first end
  Vec2 normal{0.0, 1.0};  // half plane: unit normal pointing into the free side
  Vec2 end;               // segment: second end point (length)
};

// Contact law parameters (docs/theory.md section 3). One material for all pairs.
struct Material {
  double friction = 0.3;          // Coulomb coefficient mu, >= 0
  double rolling_friction = 0.0;  // mu_r, >= 0; threshold |M| <= mu_r l_r (R_n + b F_c)
  double cohesion_force = 0.0;    // F_c, force, >= 0
  double cohesion_range = 0.0;    // d_c, length, >= 0
  // l_r of the rolling threshold (length), >= 0: 0 is the pair's reduced radius
  // r_red = r_a r_b / (r_a + r_b) (r_a on a wall); a positive value is one length for every pair.
  double rolling_length = 0.0;
  // beta, >= 0: a bond's rolling threshold is mu_r l_r (R_n + (1 + beta) F_c), a moment capacity
  // mu_r l_r beta F_c that the bond keeps even at full tension (eq. 11b). 0: the plain law.
  double bond_moment = 0.0;
};

// Which contacts are cohesive (docs/theory.md section 3.2).
enum class CohesionMode : std::uint8_t {
  all_in_range = 0,  // every pair with gap < d_c attracts with F_c (preparation, settling)
  bonded = 1,        // only pairs whose persistent `bonded` flag is set (living quicksand)
};

// Which implementation sweeps the contact rows (docs/decisions/0006-solver-performance.md). All
// solve eqs. (8)-(14) to the same tolerance; they differ in speed and in the visiting order.
enum class SolverKernel : std::uint8_t {
  // The scalar reference: ContactRow records in a fresh uniformly random permutation per sweep.
  reference = 0,
  // Same order distribution (a fresh uniformly random permutation per sweep from State::rng),
  // compact 128-byte rows, prefetching, no work for provably idle rows. Agrees with `reference`
  // within the solver tolerance (tests/engine/solver_kernel_test.cpp); not bit-identical to it.
  fast = 1,
  // Graph-coloured Gauss-Seidel: rows of one colour share no disc; each step the rows are
  // coloured greedily in a random order and each sweep visits the colours in a fresh random
  // order. Runs on `threads` threads; bit-identical for any thread count. With `anderson` > 0
  // the sweeps are Anderson-mixed (one colour order while mixing) on one thread.
  colored = 2,
  // Domain-wise Gauss-Seidel (docs/model.md section 8): the rows, in memory order, are cut into
  // `domains` runs; each sweep visits every domain's rows in a fresh random order, the domains on
  // `threads` threads at once, and the rows between domains on the first thread while the others
  // sweep the rows away from them. Bit-identical for any thread count at a given `domains`.
  domains = 3,
  // The default: the kernel measured faster for the scene's contact law, chosen at every solve
  // by kernel_in_use() below (docs/decisions/0014-automatic-kernel.md).
  automatic = 4,
};

// The kernels' names, indexed by their enum value, as scene files and tools spell them.
inline constexpr std::string_view solver_kernel_names[] = {"reference", "fast", "colored",
                                                           "domains", "auto"};
// The kernel of that name; nullopt for any other text.
constexpr std::optional<SolverKernel> parse_solver_kernel(std::string_view name) {
  for (std::size_t k = 0; k < std::size(solver_kernel_names); ++k) {
    if (name == solver_kernel_names[k]) return static_cast<SolverKernel>(k);
  }
  return std::nullopt;
}

struct SolverSettings {
  double dt = 1e-3;         // time step (time), > 0
  double tolerance = 1e-4;  // global relative criterion eq. (14), > 0
  int min_sweeps = 20;      // >= 1
  int max_sweeps = 10000;   // >= min_sweeps
  // Optional local criterion, eq. (14b): the largest relative-velocity correction any row made in
  // the last sweep (length / time). 0 disables it.
  double velocity_tolerance = 0.0;
  std::uint64_t seed = 1;  // seeds the sweep-order generator
  double skin = 0.0;       // extra candidate distance (length) beyond eq. (15), >= 0
  SolverKernel kernel = SolverKernel::automatic;
  // Over-relaxation factor omega of the projected Gauss-Seidel update (R <- proj(R - omega k U));
  // 1 is plain NSGS. The fixed point is the same for any omega in (0, 2). Not used by `reference`.
  double relaxation = 1.0;
  int threads = 1;  // worker threads of the `colored` kernel, >= 1 (1 while anderson > 0)
  // Anderson acceleration of the `colored` kernel's sweeps (docs/theory.md section 4.1): the
  // number of earlier sweeps mixed, in [0, 8]; 0 is plain NSGS.
  int anderson = 0;
  int anderson_every = 1;  // sweeps between two mixings, >= 1
  int domains = 2;         // domains of the `domains` kernel, >= 1
};

// The kernel a solve runs: the settings' own, or for `automatic` the one measured faster for the
// contact law (docs/decisions/0014-automatic-kernel.md): `colored` for frictional discs without
// cohesion and without rolling friction (fewer and cheaper sweeps), `fast` for every other law
// (as fast there, and the reference's trajectory). Fixed by the material, so a run keeps one.
constexpr SolverKernel kernel_in_use(const SolverSettings& solver, const Material& material) {
  if (solver.kernel != SolverKernel::automatic) return solver.kernel;
  const bool plain = material.cohesion_force == 0.0 && material.rolling_friction == 0.0;
  return plain ? SolverKernel::colored : SolverKernel::fast;
}

struct WorldDef {
  Vec2 gravity{0.0, -1.0};       // acceleration (length / time^2)
  double fluid_density = 0.0;    // buoyancy: gravity on a disc is scaled by 1 - rho_f / rho
  double fluid_viscosity = 0.0;  // Stokes drag eta (force time / length^2), 0 = off
  bool periodic_x = false;       // periodic in x over [x_min, x_max)
  double x_min = 0.0;
  double x_max = 0.0;
  Material material;
  CohesionMode cohesion = CohesionMode::all_in_range;
  double bond_time = 1e300;  // tau_bond (time): closed this long, a contact bonds
  SolverSettings solver;
};

// Fixed while stepping (changes only through World's add, remove and set calls). Arrays are
// (discs x 1).
struct Model {
  WorldDef def;
  std::vector<double> radius;         // length
  std::vector<double> density;        // mass / area
  std::vector<double> mass;           // mass
  std::vector<double> inertia;        // mass length^2, m r^2 / 2
  std::vector<double> gravity_scale;  // 1 - rho_f / rho (buoyancy)
  std::vector<double> drag;           // linear Stokes coefficient 6 pi eta r (force time / length)
  std::vector<double> rotational_drag;  // 8 pi eta r^3 (force length time)
  std::vector<Motion> motion;
  std::vector<std::uint8_t> can_bond;
  std::vector<WallDef> walls;
  std::size_t disc_count() const { return radius.size(); }
};

// What a Model is made from: the definition, the walls and the per-disc inputs. World derives
// every other per-disc array (mass, inertia, buoyancy, drag) from them, so a Model rebuilt from
// its inputs is bit-identical to the original (checkpoints store exactly these).
struct ModelInputs {
  WorldDef def;
  std::vector<WallDef> walls;
  std::vector<double> radius;          // (discs x 1) length
  std::vector<double> density;         // (discs x 1) mass / area
  std::vector<Motion> motion;          // (discs x 1)
  std::vector<std::uint8_t> can_bond;  // (discs x 1)
};

// Memory of one candidate pair, kept from step to step (warm start, bonds). `b` is a disc index,
// or `wall_flag | w` for wall w. Records are sorted by key().
struct ContactMemory {
  static constexpr std::uint32_t wall_flag = 0x80000000u;
  std::uint32_t a = 0;
  std::uint32_t b = 0;
  double normal_force = 0.0;      // R_n (force), > 0 repulsive
  double tangential_force = 0.0;  // R_t (force)
  double rolling_torque = 0.0;    // M (force length)
  // How long the contact has been closed without a break (time); > 0 when it was closed in the
  // last step (is_closed, qs/diagnostics.h).
  double closed_time = 0.0;
  std::uint8_t bonded = 0;
  std::uint64_t key() const { return (std::uint64_t{a} << 32u) | b; }
  bool with_wall() const { return (b & wall_flag) != 0; }
  friend bool operator==(const ContactMemory&, const ContactMemory&) = default;
};

struct State {
  double time = 0.0;
  std::uint64_t step = 0;
  std::vector<Vec2> position;            // length
  std::vector<double> angle;             // rad
  std::vector<Vec2> velocity;            // length / time
  std::vector<double> angular_velocity;  // rad / time
  std::vector<Vec2> force;               // external force applied by the caller (force)
  std::vector<double> torque;            // external torque applied by the caller (force length)
  std::vector<ContactMemory> contacts;   // sorted by key
  Rng rng;                               // sweep order
  friend bool operator==(const State&, const State&) = default;
};

// The work of every force over one step (docs/theory.md section 2.1): each force times the
// mid-step velocity (v + v+)/2 times dt, summed over the discs or the contact rows. For the dynamic
// discs, eq. (7c):
//   kinetic energy after - kinetic_before = external + drag + cohesion + normal + tangential
//                                           + rolling + prescribed
// to round-off, converged or not. All in energy units (force length).
struct StepWork {
  double external = 0.0;        // gravity (buoyant) and the caller's forces and torques
  double drag = 0.0;            // Stokes drag (<= 0)
  double cohesion = 0.0;        // normal rows held at the cohesive bound R_n = -b F_c (< 0 opening)
  double normal = 0.0;          // every other normal row: contacts and impacts
  double tangential = 0.0;      // Coulomb rows (sliding, and the stopping of slip)
  double rolling = 0.0;         // rolling rows
  double prescribed = 0.0;      // done by prescribed discs through their contacts
  double kinetic_before = 0.0;  // kinetic energy of the dynamic discs at the start of the step
  double total() const {
    return external + drag + cohesion + normal + tangential + rolling + prescribed;
  }
};

// A step gone wrong numerically, as the check stage after integration finds it (src/engine/
// check.cpp, docs/reliability.md). The engine only reports it; the caller decides.
enum class StepFault : std::uint8_t {
  none = 0,
  non_finite = 1,     // a disc's position, angle or velocity, or the kinetic energy, is not finite
  overlap = 2,        // a pair ends the step overlapping by more than half its smaller radius
  energy_growth = 3,  // undriven, the kinetic energy grew beyond what gravity and cohesion give
};

// What one step did. Kept as data; the engine prints nothing.
struct StepStats {
  int sweeps = 0;                        // NSGS sweeps used
  double residual = 0.0;                 // final value of eq. (14)'s ratio
  double max_velocity_correction = 0.0;  // eq. (14b) in the last sweep (length / time)
  bool hit_cap = false;                  // max_sweeps reached before the tolerance
  int candidates = 0;                    // contact rows solved
  int closed = 0;                        // rows whose R_n ended above its lower bound
                                         // (SolvedContact::active)
  int sliding = 0;                       // closed, |R_t| at the Coulomb threshold
  int rolling = 0;                       // closed, |M| at the rolling threshold
  int cohesive = 0;                      // rows with cohesion active (b = 1)
  int bonds_formed = 0;
  int bonds_broken = 0;
  double max_overlap = 0.0;     // max(-gap) over rows at the start of the step (length)
  double mean_overlap = 0.0;    // mean(-gap) over overlapping rows (length)
  double kinetic_energy = 0.0;  // after the step
  StepWork work;                // the work of every force over the step
  // The first fault the check stage found, the disc it names, for an overlap the other body (a
  // disc, or ContactMemory::wall_flag | w), and the overlap (length) or the energy excess.
  StepFault fault = StepFault::none;
  std::uint32_t fault_disc = 0;
  std::uint32_t fault_other = 0;
  double fault_value = 0.0;
  // Wall-clock time of each stage of World::step (seconds), in the order they run.
  double seconds_broad_phase = 0.0;    // candidate pairs
  double seconds_contacts = 0.0;       // contact rows and the memory carried over
  double seconds_free_velocity = 0.0;  // free velocities
  double seconds_solve = 0.0;          // warm start and sweeps
  double seconds_work = 0.0;           // the work of the forces
  double seconds_bonds = 0.0;          // contact memory and bond life cycle
  double seconds_integrate = 0.0;      // positions, time, kinetic energy
  double seconds_check = 0.0;          // the numerical-fault check
  double seconds_step() const {
    return seconds_broad_phase + seconds_contacts + seconds_free_velocity + seconds_solve +
           seconds_work + seconds_bonds + seconds_integrate + seconds_check;
  }
};

// Force that the contacts exerted on a wall over the last step.
struct WallLoad {
  Vec2 force;
};

// One contact as the last step solved it (World::solved_contact). Its forces are those of the
// ContactMemory it is aligned with.
struct SolvedContact {
  Vec2 normal;         // unit normal from a to b at the start of the step
  double gap = 0.0;    // gap at the start of the step (length), < 0 is overlap
  double reach = 0.0;  // r_a + gap + r_b: from the centre of a along the normal to the centre
                       // of b, or to the contact point on a wall (r_b = 0) (length)
  // R_n ended above its lower bound -b F_c: the contact carries load (StepStats::closed counts
  // these). Not the same as is_closed, which also counts a gap predicted to shut.
  bool active = false;
};

}  // namespace qs
