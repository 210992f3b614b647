// quicksand engine: 2D non-smooth contact dynamics (Moreau-Jean, theta = 1) of discs and walls
// with Signorini, Coulomb friction, rolling friction and constant-force cohesion.
//
// The engine never parses files, prints or writes output. A World holds
//   - a Model: what is fixed while stepping (radii, masses, walls, material, settings),
//   - a State: exactly what a bit-exact restart needs (positions, velocities, external loads,
//     the per-pair contact memory with impulses and bonds, the solver's random generator),
//   - scratch: per-step contact rows and statistics, private to the engine.
// The types are in qs/types.h. Equations are numbered as in docs/theory.md.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "qs/diagnostics.h"
#include "qs/types.h"

namespace qs {

namespace detail {
struct StepScratch;  // src/engine/stages.h
}  // namespace detail

class World {
 public:
  explicit World(const WorldDef& def);
  // A World made from saved data: the model from its inputs, as add_wall and add_disc make it,
  // and `state` as it is (a checkpoint's restore). The state's per-disc arrays must have the
  // inputs' disc count.
  World(const ModelInputs& inputs, State state);
  // Copies carry the last step's contacts too (solved_contact, wall_loads). A moved-from World
  // may only be assigned to or destroyed.
  World(const World& other);
  World& operator=(const World& other);
  World(World&& other) noexcept;
  World& operator=(World&& other) noexcept;
  ~World();

  // Adds a disc and returns its index. Discs are numbered in the order they are added.
  int add_disc(const DiscDef& disc);
  int add_wall(const WallDef& wall);
  // Removes the listed discs; the remaining keep their order and are renumbered densely.
  // Contact memory of the removed discs is dropped.
  void remove_discs(std::span<const int> indices);

  // Advances the state by one time step dt (docs/theory.md section 2).
  void step();

  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  // Direct access to the state, e.g. to set external forces or prescribed velocities. The
  // arrays must keep the model's disc count.
  State& mutable_state() { return state_; }
  // Settings that may change between steps (not geometry). Use with care: changing them mid-run
  // is part of the experiment's protocol. The fluid's density and viscosity are baked into each
  // disc when it is added: change the viscosity with set_fluid_viscosity.
  WorldDef& mutable_def() { return model_.def; }
  void set_cohesion_force(double fc) { model_.def.material.cohesion_force = fc; }
  // The per-disc settings an experiment changes. A disc made prescribed keeps the velocity its
  // State holds.
  void set_motion(int disc, Motion motion);
  void set_can_bond(int disc, bool can_bond);
  // The Stokes drag viscosity eta, with every disc's drag coefficients following (as add_disc
  // would make them).
  void set_fluid_viscosity(double viscosity);
  // What the model is made from (World(inputs, state) gives it back bit for bit).
  ModelInputs inputs() const;

  const StepStats& last_stats() const { return stats_; }
  // The contacts the last step solved are state().contacts[k] for k < solved_contact_count();
  // solved_contact(k) gives their geometry (none before the first step, after remove_discs, or
  // in a World made from saved data).
  std::size_t solved_contact_count() const;
  SolvedContact solved_contact(std::size_t k) const;

  // Force each wall received from the contacts in the last step.
  std::vector<WallLoad> wall_loads() const;
  // Bonds every contact closed in the last step (is_closed; the "restore cohesion" operation):
  // returns the number of bonds made.
  int bond_closed_contacts();

 private:
  void add_disc_model(double radius, double density, Motion motion, bool can_bond);

  Model model_;
  State state_;
  StepStats stats_;
  // Per-step scratch: rebuilt every step, never part of the state.
  std::unique_ptr<detail::StepScratch> scratch_;
};

}  // namespace qs
