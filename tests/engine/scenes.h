// Small scenes shared by the engine tests.
#pragma once

#include <cmath>
#include <numbers>

#include "qs/world.h"

namespace qs::test {

inline WallDef floor_at(double y) {
  return {WallShape::half_plane, {0.0, y}, {0.0, 1.0}, {}};
}
inline WallDef left_wall_at(double x) {
  return {WallShape::half_plane, {x, 0.0}, {1.0, 0.0}, {}};
}
inline WallDef right_wall_at(double x) {
  return {WallShape::half_plane, {x, 0.0}, {-1.0, 0.0}, {}};
}

// A box of width `width` filled row by row with `count` discs of radii uniform in
// [r_lo, r_hi] on a jittered lattice of spacing 1.3 (no initial overlap).
// With side_walls false the world must be periodic in x over [0, width).
inline void fill_box(World& world, int count, double width, std::uint64_t seed, double r_lo = 0.4,
                     double r_hi = 0.6, bool side_walls = true) {
  world.add_wall(floor_at(0.0));
  if (side_walls) {
    world.add_wall(left_wall_at(0.0));
    world.add_wall(right_wall_at(width));
  }
  Rng rng(seed);
  const int per_row = static_cast<int>(width / 1.3);
  for (int i = 0; i < count; ++i) {
    DiscDef d;
    d.radius = rng.uniform(r_lo, r_hi);
    d.position = {0.65 + 1.3 * (i % per_row) + rng.uniform(-0.04, 0.04),
                  0.65 + 1.3 * (i / per_row)};
    world.add_disc(d);
  }
}

inline double total_weight(const World& world) {
  double w = 0.0;
  for (std::size_t i = 0; i < world.model().disc_count(); ++i) {
    w += world.model().mass[i] * world.model().gravity_scale[i] * length(world.model().def.gravity);
  }
  return w;
}

// 240 discs settled for 25 time units in a periodic box 13 wide (no frictional side wall shares
// the load, so statics fixes the floor force at the weight), then 20 steps at eps = 1e-8: static
// forces need a converged solve. `solver` gives the kernel and its settings; dt, tolerance and
// min_sweeps are set here.
inline World settled_periodic_pile(SolverSettings solver) {
  WorldDef def;
  solver.dt = 0.01;
  solver.tolerance = 1e-4;
  solver.min_sweeps = 1;
  def.solver = solver;
  def.periodic_x = true;
  def.x_min = 0.0;
  def.x_max = 13.0;
  World world(def);
  fill_box(world, 240, 13.0, 5, 0.4, 0.6, false);
  for (int s = 0; s < 2500; ++s)
    world.step();
  world.mutable_def().solver.tolerance = 1e-8;
  for (int s = 0; s < 20; ++s)
    world.step();
  return world;
}

}  // namespace qs::test
