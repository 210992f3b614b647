// A small cohesive pile, stepped until it has contacts and bonds, shared by the io tests.
#pragma once

#include "io/particles.h"
#include "io/scene.h"

namespace qs::io::test {

inline const char* const pile_scene = R"(
[material]
friction = 0.4
cohesion_force = 0.2
cohesion_range = 0.05
cohesion = "bonded"
bond_time = 0.1
[solver]
dt = 0.01
[[particles]]
kind = "lattice"
count = 40
columns = 8
origin = [0.6, 0.6]
spacing = 1.25
jitter = 0.05
radius = { min = 0.4, max = 0.6 }
[[bodies]]
name = "probe"
position = [5.0, 8.0]
force = [0.5, 0.0]
[[walls]]
kind = "half_plane"
point = [0, 0]
normal = [0, 1]
[[walls]]
kind = "half_plane"
point = [0, 0]
normal = [1, 0]
[[walls]]
kind = "segment"
point = [10.5, 0]
end = [10.5, 12]
[stop]
steps = 1000
)";

inline Scene make_scene() {
  return parse_scene(pile_scene, "pile.toml");
}

inline World make_world(const Scene& scene, int steps) {
  World world = build_world(scene, make_discs(scene));
  for (int s = 0; s < steps; ++s)
    world.step();
  return world;
}

}  // namespace qs::io::test
