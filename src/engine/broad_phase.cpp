// Cell-list broad phase. Discs are binned into square-ish cells at least as wide as the largest
// interaction distance (2 r_max + cutoff), so every candidate of a disc lies in the 3 x 3 block
// of cells around its own. Output is sorted by (a, b), which the contact memory merge relies on.
#include "broad_phase.h"

#include <algorithm>
#include <cmath>

#include "geometry.h"

namespace qs {
namespace {

// Cell coordinate of value v in a grid starting at lo with spacing h and n cells; out-of-range
// and non-finite values are clamped, which keeps the cell list valid (merely slower) for them.
std::uint32_t cell_coordinate(double v, double lo, double h, std::uint32_t n) {
  const double c = std::floor((v - lo) / h);
  if (!(c > 0.0)) return 0;  // also NaN
  if (c >= static_cast<double>(n - 1)) return n - 1;
  return static_cast<std::uint32_t>(c);
}

void append_wall_candidates(const Model& model, std::uint32_t a, Vec2 x, double cutoff,
                            std::vector<CandidatePair>& out) {
  for (std::uint32_t w = 0; w < model.walls.size(); ++w) {
    Vec2 n;
    if (detail::wall_gap(model.walls[w], x, model.radius[a], &n) < cutoff) {
      out.push_back({a, ContactMemory::wall_flag | w});
    }
  }
}

}  // namespace

void find_candidates(const Model& model, std::span<const Vec2> position, double cutoff,
                     CellList& cells, std::vector<CandidatePair>& out) {
  const auto count = static_cast<std::uint32_t>(model.disc_count());
  if (count == 0) return;
  const double width = detail::periodic_width(model.def);

  double r_max = 0.0;
  double x_lo = position[0].x, x_hi = position[0].x, y_lo = position[0].y, y_hi = position[0].y;
  for (std::uint32_t i = 0; i < count; ++i) {
    r_max = std::max(r_max, model.radius[i]);
    x_lo = std::min(x_lo, position[i].x);
    x_hi = std::max(x_hi, position[i].x);
    y_lo = std::min(y_lo, position[i].y);
    y_hi = std::max(y_hi, position[i].y);
  }
  if (width > 0.0) {
    x_lo = model.def.x_min;
    x_hi = model.def.x_max;
  }
  if (!std::isfinite(x_hi - x_lo) || !std::isfinite(y_hi - y_lo)) {
    x_lo = y_lo = 0.0;
    x_hi = y_hi = 1.0;
  }
  // The cell edge h must cover the largest interaction distance. Grow it if a sparse, extended
  // configuration would need more than ~4 cells per disc.
  double h = std::max(2.0 * r_max + std::max(cutoff, 0.0), 1e-300);
  std::uint32_t nx = 1, ny = 1;
  double hx = h;
  for (;;) {
    const double cx =
        width > 0.0 ? std::max(1.0, std::floor(width / h)) : std::floor((x_hi - x_lo) / h) + 1.0;
    const double cy = std::floor((y_hi - y_lo) / h) + 1.0;
    if (cx * cy <= 4.0 * count + 64.0) {
      nx = static_cast<std::uint32_t>(cx);
      ny = static_cast<std::uint32_t>(cy);
      hx = width > 0.0 ? width / cx : h;
      break;
    }
    h *= 1.5;
  }
  const std::uint32_t cell_count = nx * ny;

  cells.cell_start.assign(cell_count + 1, 0);
  cells.cell_of.resize(count);
  cells.body_of.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    double x = position[i].x;
    if (width > 0.0) x = x_lo + (x - x_lo) - width * std::floor((x - x_lo) / width);
    const std::uint32_t c =
        cell_coordinate(position[i].y, y_lo, h, ny) * nx + cell_coordinate(x, x_lo, hx, nx);
    cells.cell_of[i] = c;
    ++cells.cell_start[c + 1];
  }
  for (std::uint32_t c = 0; c < cell_count; ++c)
    cells.cell_start[c + 1] += cells.cell_start[c];
  {
    std::vector<std::uint32_t>& fill = cells.scratch;
    fill.assign(cells.cell_start.begin(), cells.cell_start.end() - 1);
    for (std::uint32_t i = 0; i < count; ++i)
      cells.body_of[fill[cells.cell_of[i]]++] = i;
  }

  std::vector<std::uint32_t>& near = cells.scratch;
  for (std::uint32_t a = 0; a < count; ++a) {
    near.clear();
    const std::uint32_t ca = cells.cell_of[a];
    const std::uint32_t cx = ca % nx, cy = ca / nx;
    // Neighbour columns, each once even when the periodic grid is narrower than three cells.
    std::uint32_t columns[3];
    int column_count = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      std::int64_t c = static_cast<std::int64_t>(cx) + dx;
      if (width > 0.0) {
        c = (c + nx) % nx;
      } else if (c < 0 || c >= nx) {
        continue;
      }
      const auto col = static_cast<std::uint32_t>(c);
      if (std::find(columns, columns + column_count, col) == columns + column_count) {
        columns[column_count++] = col;
      }
    }
    const std::uint32_t row_lo = cy > 0 ? cy - 1 : 0;
    const std::uint32_t row_hi = std::min(cy + 1, ny - 1);
    for (std::uint32_t row = row_lo; row <= row_hi; ++row) {
      for (int k = 0; k < column_count; ++k) {
        const std::uint32_t c = row * nx + columns[k];
        for (std::uint32_t s = cells.cell_start[c]; s < cells.cell_start[c + 1]; ++s) {
          const std::uint32_t b = cells.body_of[s];
          if (b <= a) continue;
          Vec2 n;
          if (detail::disc_gap(position[a], model.radius[a], position[b], model.radius[b], width,
                               &n) < cutoff) {
            near.push_back(b);
          }
        }
      }
    }
    std::sort(near.begin(), near.end());
    for (std::uint32_t b : near)
      out.push_back({a, b});
    append_wall_candidates(model, a, position[a], cutoff, out);
  }
}

void find_candidates_brute_force(const Model& model, std::span<const Vec2> position, double cutoff,
                                 std::vector<CandidatePair>& out) {
  const auto count = static_cast<std::uint32_t>(model.disc_count());
  const double width = detail::periodic_width(model.def);
  for (std::uint32_t a = 0; a < count; ++a) {
    for (std::uint32_t b = a + 1; b < count; ++b) {
      Vec2 n;
      if (detail::disc_gap(position[a], model.radius[a], position[b], model.radius[b], width, &n) <
          cutoff) {
        out.push_back({a, b});
      }
    }
    append_wall_candidates(model, a, position[a], cutoff, out);
  }
}

}  // namespace qs
