// Narrow phase: gaps and normals of disc-disc and disc-wall pairs (docs/theory.md eq. 1).
#pragma once

#include "qs/types.h"

namespace qs::detail {

// Minimum-image x separation for a periodic box of width `width` (0: not periodic).
inline double wrap_dx(double dx, double width) {
  if (width > 0.0) {
    if (dx > 0.5 * width) {
      dx -= width;
    } else if (dx < -0.5 * width) {
      dx += width;
    }
  }
  return dx;
}

inline double periodic_width(const WorldDef& def) {
  return def.periodic_x ? def.x_max - def.x_min : 0.0;
}

// Gap and unit normal (from the disc towards the wall) of disc centre x, radius r, and a wall.
double wall_gap(const WallDef& wall, Vec2 x, double r, Vec2* normal);

// Gap and unit normal from a to b of two discs.
inline double disc_gap(Vec2 xa, double ra, Vec2 xb, double rb, double width, Vec2* normal) {
  Vec2 d{wrap_dx(xb.x - xa.x, width), xb.y - xa.y};
  const double dist = length(d);
  if (dist > 0.0) {
    *normal = (1.0 / dist) * d;
  } else {
    *normal = {0.0, 1.0};  // coincident centres: any direction; pick +y for determinism
  }
  return dist - ra - rb;
}

}  // namespace qs::detail
