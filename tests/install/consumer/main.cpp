// A disc dropped onto a floor comes to rest on it, and the floor then carries exactly its weight:
// the README's "Using the engine" example, built against an installed quicksand.
#include <cmath>
#include <cstdio>

#include "qs/world.h"

int main() {
  qs::WorldDef def;
  def.gravity = {0.0, -9.81};
  def.solver.dt = 1e-3;
  qs::World world(def);
  world.add_wall({qs::WallShape::half_plane, {0, 0}, {0, 1}, {}});  // the floor y = 0
  const int disc = world.add_disc({.position = {0.0, 2.0}, .radius = 0.5, .density = 3.0});
  for (int s = 0; s < 2000; ++s)
    world.step();
  const double weight = world.model().mass[disc] * 9.81;
  const double load = -world.wall_loads().at(0).force.y;
  const double y = world.state().position[disc].y;
  std::printf("consumer: disc at y = %.9f (radius 0.5), floor load %.9g, weight %.9g\n", y, load,
              weight);
  const bool ok = std::abs(y - 0.5) < 1e-6 && std::abs(load - weight) < 1e-6 * weight &&
                  world.last_stats().closed == 1;
  std::puts(ok ? "consumer: OK" : "consumer: FAILED");
  return ok ? 0 : 1;
}
