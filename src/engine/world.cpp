// World: the model and state it holds, their changes, and the time step of docs/theory.md
// section 2 as a list of stages (src/engine/stages.h).
#include "qs/world.h"

#include <algorithm>
#include <chrono>
#include <numbers>

#include "qs/diagnostics.h"
#include "qs/fields.h"
#include "stages.h"

namespace qs {
namespace {

// Times consecutive stages: each lap() is the time since the one before (or the start).
class StageTimer {
 public:
  double lap() {
    const Clock::time_point now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return seconds;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_ = Clock::now();
};

template <class T>
void erase_indices(std::vector<T>& v, std::span<const std::uint8_t> removed) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!removed[i]) v[out++] = v[i];
  }
  v.resize(out);
}

// The Stokes drag coefficients of a disc of radius r: 6 pi eta r and 8 pi eta r^3.
double linear_drag(double eta, double r) {
  return 6.0 * std::numbers::pi * eta * r;
}
double rotational_drag(double eta, double r) {
  return 8.0 * std::numbers::pi * eta * r * r * r;
}

}  // namespace

World::World(const WorldDef& def) : scratch_(std::make_unique<detail::StepScratch>()) {
  model_.def = def;
  state_.rng = Rng(def.solver.seed);
}

World::World(const ModelInputs& inputs, State state) : World(inputs.def) {
  for (const WallDef& w : inputs.walls)
    add_wall(w);
  for (std::size_t i = 0; i < inputs.radius.size(); ++i)
    add_disc_model(inputs.radius[i], inputs.density[i], inputs.motion[i], inputs.can_bond[i] != 0);
  state_ = std::move(state);
}

World::World(const World& other)
    : model_(other.model_),
      state_(other.state_),
      stats_(other.stats_),
      scratch_(std::make_unique<detail::StepScratch>(*other.scratch_)) {}

World& World::operator=(const World& other) {
  if (this != &other) *this = World(other);
  return *this;
}

World::World(World&& other) noexcept = default;
World& World::operator=(World&& other) noexcept = default;
World::~World() = default;

void World::add_disc_model(double radius, double density, Motion motion, bool can_bond) {
  const double area = std::numbers::pi * radius * radius;
  const double mass = density * area;
  const double eta = model_.def.fluid_viscosity;
  model_.radius.push_back(radius);
  model_.density.push_back(density);
  model_.mass.push_back(mass);
  model_.inertia.push_back(0.5 * mass * radius * radius);
  model_.gravity_scale.push_back(1.0 - model_.def.fluid_density / density);
  model_.drag.push_back(linear_drag(eta, radius));
  model_.rotational_drag.push_back(rotational_drag(eta, radius));
  model_.motion.push_back(motion);
  model_.can_bond.push_back(can_bond ? 1 : 0);
}

int World::add_disc(const DiscDef& disc) {
  add_disc_model(disc.radius, disc.density, disc.motion, disc.can_bond);
  state_.position.push_back(disc.position);
  state_.angle.push_back(disc.angle);
  state_.velocity.push_back(disc.velocity);
  state_.angular_velocity.push_back(disc.angular_velocity);
  state_.force.push_back({});
  state_.torque.push_back(0.0);
  return static_cast<int>(model_.radius.size() - 1);
}

int World::add_wall(const WallDef& wall) {
  model_.walls.push_back(wall);
  return static_cast<int>(model_.walls.size() - 1);
}

void World::remove_discs(std::span<const int> indices) {
  const std::size_t count = model_.disc_count();
  std::vector<std::uint8_t> removed(count, 0);
  for (int i : indices) {
    if (i >= 0 && static_cast<std::size_t>(i) < count) removed[i] = 1;
  }
  std::vector<std::uint32_t> new_index(count, 0);
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < count; ++i)
    new_index[i] = removed[i] ? 0xffffffffu : next++;

  erase_indices(model_.radius, removed);
  erase_indices(model_.density, removed);
  erase_indices(model_.mass, removed);
  erase_indices(model_.inertia, removed);
  erase_indices(model_.gravity_scale, removed);
  erase_indices(model_.drag, removed);
  erase_indices(model_.rotational_drag, removed);
  erase_indices(model_.motion, removed);
  erase_indices(model_.can_bond, removed);
  for_each_disc_array(state_, [&](const char*, auto& array) { erase_indices(array, removed); });

  // The renumbering is monotonic, so the memory stays sorted by key.
  std::size_t out = 0;
  for (const ContactMemory& c : state_.contacts) {
    if (removed[c.a]) continue;
    if (!c.with_wall() && removed[c.b]) continue;
    ContactMemory kept = c;
    kept.a = new_index[c.a];
    if (!c.with_wall()) kept.b = new_index[c.b];
    state_.contacts[out++] = kept;
  }
  state_.contacts.resize(out);
  scratch_->rows.clear();
}

void World::set_motion(int disc, Motion motion) {
  model_.motion[static_cast<std::size_t>(disc)] = motion;
}

void World::set_can_bond(int disc, bool can_bond) {
  model_.can_bond[static_cast<std::size_t>(disc)] = can_bond ? 1 : 0;
}

void World::set_fluid_viscosity(double viscosity) {
  model_.def.fluid_viscosity = viscosity;
  for (std::size_t i = 0; i < model_.disc_count(); ++i) {
    model_.drag[i] = linear_drag(viscosity, model_.radius[i]);
    model_.rotational_drag[i] = rotational_drag(viscosity, model_.radius[i]);
  }
}

ModelInputs World::inputs() const {
  return {model_.def, model_.walls, model_.radius, model_.density, model_.motion, model_.can_bond};
}

void World::step() {
  detail::StepScratch& scratch = *scratch_;
  stats_ = StepStats{};
  const double kinetic_before = kinetic_energy(model_, state_);  // for the check stage
  StageTimer timer;
  detail::find_candidate_pairs(model_, state_, scratch);
  stats_.seconds_broad_phase = timer.lap();
  detail::build_contact_rows(model_, state_, scratch, stats_);
  stats_.seconds_contacts = timer.lap();
  detail::compute_free_velocities(model_, state_, scratch);
  stats_.seconds_free_velocity = timer.lap();
  detail::solve_contacts(model_, state_, scratch, stats_);
  stats_.seconds_solve = timer.lap();
  detail::account_work(model_, state_, *scratch_, stats_);
  stats_.seconds_work = timer.lap();
  detail::update_contact_memory(model_, state_, scratch, stats_);
  stats_.seconds_bonds = timer.lap();
  detail::integrate(model_, state_, scratch, stats_);
  stats_.seconds_integrate = timer.lap();
  detail::check_step(model_, state_, scratch, kinetic_before, stats_);
  stats_.seconds_check = timer.lap();
}

std::size_t World::solved_contact_count() const {
  return std::min(scratch_->rows.size(), state_.contacts.size());
}

SolvedContact World::solved_contact(std::size_t k) const {
  const ContactRow& row = scratch_->rows[k];
  return {row.n, row.gap, model_.radius[row.a] + row.gap + row.rb, is_active(row)};
}

std::vector<WallLoad> World::wall_loads() const {
  std::vector<WallLoad> loads(model_.walls.size());
  const std::vector<ContactRow>& rows = scratch_->rows;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ContactMemory& mem = state_.contacts[k];
    if (!mem.with_wall()) continue;
    const ContactRow& row = rows[k];
    loads[mem.b & ~ContactMemory::wall_flag].force += row.rn * row.n + row.rt * rot90(row.n);
  }
  return loads;
}

int World::bond_closed_contacts() {
  int made = 0;
  for (ContactMemory& mem : state_.contacts) {
    if (!mem.bonded && detail::can_bond(model_, mem.a, mem.b) && is_closed(mem)) {
      mem.bonded = 1;
      ++made;
    }
  }
  return made;
}

}  // namespace qs
