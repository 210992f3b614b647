#include "geometry.h"

#include <algorithm>

#include "qs/diagnostics.h"

namespace qs::detail {

double wall_gap(const WallDef& wall, Vec2 x, double r, Vec2* normal) {
  if (wall.shape == WallShape::half_plane) {
    *normal = -wall.normal;
    return dot(x - wall.point, wall.normal) - r;
  }
  // Segment: the closest point q on [point, end] to x.
  const Vec2 e = wall.end - wall.point;
  const double len2 = dot(e, e);
  double s = len2 > 0.0 ? dot(x - wall.point, e) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const Vec2 q = wall.point + s * e;
  const Vec2 d = q - x;
  const double dist = length(d);
  if (dist > 0.0) {
    *normal = (1.0 / dist) * d;
  } else {
    *normal = {-e.y, e.x};
    const double l = length(*normal);
    *normal = l > 0.0 ? (1.0 / l) * *normal : Vec2{0.0, -1.0};
  }
  return dist - r;
}

}  // namespace qs::detail

namespace qs {

double contact_gap(const Model& model, std::span<const Vec2> position, std::uint32_t a,
                   std::uint32_t b, Vec2* normal) {
  if ((b & ContactMemory::wall_flag) != 0) {
    const WallDef& wall = model.walls[b & ~ContactMemory::wall_flag];
    return detail::wall_gap(wall, position[a], model.radius[a], normal);
  }
  return detail::disc_gap(position[a], model.radius[a], position[b], model.radius[b],
                          detail::periodic_width(model.def), normal);
}

}  // namespace qs
