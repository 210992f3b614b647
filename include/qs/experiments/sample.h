// Sample preparation (docs/preparation.md): ballistic deposition, settling under gravity with
// cohesion, the barely-stable cohesive force, loose-end removal to a target density, and the
// volume fraction. Experiments use the engine's public API only and never print.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "qs/world.h"

namespace qs::prep {

// Grains dropped one at a time at uniform random x, falling vertically, sticking at first
// contact with the deposit or the floor (docs/model.md section 3 (a)). Periodic in x over
// [0, width).
struct DepositionParams {
  int grains = 600;
  double width = 24.0;      // length; periodic
  double radius_min = 0.4;  // radii uniform in [radius_min, radius_max]
  double radius_max = 0.6;
  double density = 1.0;  // mass / area
  std::uint64_t seed = 1;
  // Layers of the deposit: 1 drops every grain before the settling; L > 1 drops them in L equal
  // layers, each landing on the previous ones as they settled (docs/preparation.md section 1).
  int layers = 1;
};

// The grains of a deposit in the order they are dropped: radius, density and x drawn from the
// seed (position.y is 0 until they land).
std::vector<DiscDef> draw_grains(const DepositionParams& params);
// Lands `grains` in order, each straight down at its x onto the floor y = 0, the discs of
// `deposit` (positions and radii) and the grains landed before it. Periodic in x over [0, width).
void land_grains(std::span<const Vec2> deposit, std::span<const double> radii, double width,
                 std::span<DiscDef> grains);
// Discs of a geometric ballistic deposit on the floor y = 0 (no dynamics).
std::vector<DiscDef> deposit_ballistic(const DepositionParams& params);

// Area fractions (docs/preparation.md eq. P1-P3).
struct VolumeFraction {
  double whole = 0.0;  // total disc area / (width * surface height)
  double bulk = 0.0;   // area fraction of the band [band_low, band_high]
  double surface_height = 0.0;
  double band_low = 0.0;
  double band_high = 0.0;
};
// Surface height: the mean over x-bins of width `bin` of the highest disc top in the bin. The
// bulk band leaves out `margin` at the floor and below the surface.
VolumeFraction measure_volume_fraction(std::span<const Vec2> position,
                                       std::span<const double> radius, double width, double bin,
                                       double margin);
// Area of the part of a disc (centre height y, radius r) between heights lo and hi.
double disc_area_in_band(double y, double r, double lo, double hi);

// Contact graph for loose-end removal: coordination counts disc-disc and disc-wall contacts.
struct ContactGraph {
  int nodes = 0;
  std::vector<std::pair<int, int>> edges;  // disc-disc contacts
  std::vector<int> wall_contacts;          // per node: number of wall contacts
};

// Removes coordination-1 nodes in random order, pass after pass, with coordinations updated
// after each removal, until none is left or `keep_going` returns false after a removal (the
// target density is reached). Returns the removed nodes in removal order.
std::vector<int> remove_loose_ends(const ContactGraph& graph, std::uint64_t seed,
                                   const std::function<bool(int removed_node)>& keep_going = {});

// The closed contacts of a world as a graph (contacts closed in the last step).
ContactGraph closed_contact_graph(const World& world);

}  // namespace qs::prep

namespace qs::prep {

// Relaxation to rest (docs/preparation.md section 2): step until, over a check window, the
// largest displacement is below `displacement_tolerance` and the kinetic energy per grain over
// m g r (mean grain) is below `energy_tolerance`, or until `max_time`.
struct RelaxParams {
  double max_time = 200.0;               // time
  double window = 1.0;                   // time between checks
  double displacement_tolerance = 1e-4;  // length
  double energy_tolerance = 1e-8;        // kinetic energy / (N m g r)
  // Abort (unstable) as soon as a bond breaks or a disc moved this far from where the relaxation
  // started; 0 disables (settling rather than a stability test).
  double avalanche_displacement = 0.0;  // length
};

struct RelaxResult {
  bool settled = false;
  bool avalanche = false;  // aborted by a break or a displacement
  double time = 0.0;       // time relaxed
  long steps = 0;
  long bonds_broken = 0;
  double max_displacement = 0.0;  // from the start of the relaxation
  double mean_sweeps = 0.0;
  long steps_capped = 0;
};

RelaxResult relax(World& world, const RelaxParams& params);

}  // namespace qs::prep
