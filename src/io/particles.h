// Discs from a scene: generated (lattice, random box fill) or read from a plain "x y r" file, and
// the World built from them. Everything here is checked before any output exists.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/scene.h"
#include "qs/world.h"

namespace qs::io {

struct DiscList {
  std::vector<DiscDef> discs;
  std::vector<std::string> origin;  // per disc, for messages: "particles.txt:17", "particles[1] #4"
  std::vector<int> body_index;      // disc index of each scene body, in scene order
};

// Parses "x y r" lines ('#' starts a comment; blank lines are skipped). `name` names the source
// in messages ("file:line:column: ..."). Throws InputError.
std::vector<DiscDef> parse_particle_text(std::string_view text, const std::string& name,
                                         std::vector<std::string>* origin = nullptr);

// Makes every disc of the scene: particle blocks in order, then the bodies.
DiscList make_discs(const Scene& scene);

// Builds the world (walls, discs, body loads) and checks the initial overlaps against
// scene.max_initial_overlap. Throws InputError naming the worst pair.
World build_world(const Scene& scene, const DiscList& discs);

}  // namespace qs::io
