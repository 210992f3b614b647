// Cell-list broad phase. Discs are binned into square-ish cells at least as wide as the largest
// interaction distance (2 r_max + cutoff), so every candidate of a disc lies in the 3 x 3 block
// of cells around its own. A few discs far larger than the rest (an intruder) are left out of the
// grid and searched for over their own reach, so they do not widen every cell. Output is sorted
// by (a, b), which the contact memory merge relies on.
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
  // A few discs larger than half the largest radius, where every other disc is at most half of it
  // (an intruder among grains), stay out of the grid, which is then sized by the others: each is
  // tested against the discs of the cells within its own reach, and every disc against them.
  std::vector<std::uint32_t>& big = cells.big;
  big.clear();
  double r_cell = r_max;
  {
    double r_rest = 0.0;
    for (std::uint32_t i = 0; i < count; ++i) {
      if (model.radius[i] > 0.5 * r_max) {
        if (big.size() <= max_big_discs) big.push_back(i);
      } else {
        r_rest = std::max(r_rest, model.radius[i]);
      }
    }
    if (big.size() <= max_big_discs && big.size() < count) {
      r_cell = r_rest;
    } else {
      big.clear();
    }
  }
  // The cell edge h must cover the largest interaction distance of two binned discs. Grow it if
  // a sparse, extended configuration would need more than ~4 cells per disc.
  double h = std::max(2.0 * r_cell + std::max(cutoff, 0.0), 1e-300);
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
  auto cell_of_position = [&](Vec2 p) {
    double x = p.x;
    if (width > 0.0) x = x_lo + (x - x_lo) - width * std::floor((x - x_lo) / width);
    return cell_coordinate(p.y, y_lo, h, ny) * nx + cell_coordinate(x, x_lo, hx, nx);
  };

  constexpr std::uint32_t not_binned = ~std::uint32_t{0};
  cells.cell_start.assign(cell_count + 1, 0);
  cells.cell_of.assign(count, 0);
  cells.body_of.resize(count - big.size());
  for (std::uint32_t i : big)
    cells.cell_of[i] = not_binned;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (cells.cell_of[i] == not_binned) continue;
    cells.cell_of[i] = cell_of_position(position[i]);
    ++cells.cell_start[cells.cell_of[i] + 1];
  }
  for (std::uint32_t c = 0; c < cell_count; ++c)
    cells.cell_start[c + 1] += cells.cell_start[c];
  {
    std::vector<std::uint32_t>& fill = cells.scratch;
    fill.assign(cells.cell_start.begin(), cells.cell_start.end() - 1);
    for (std::uint32_t i = 0; i < count; ++i) {
      if (cells.cell_of[i] != not_binned) cells.body_of[fill[cells.cell_of[i]]++] = i;
    }
  }

  std::vector<std::uint32_t>& near = cells.scratch;
  std::vector<std::uint32_t>& columns = cells.columns;
  for (std::uint32_t a = 0; a < count; ++a) {
    near.clear();
    const bool a_big = cells.cell_of[a] == not_binned;
    const std::uint32_t ca = a_big ? cell_of_position(position[a]) : cells.cell_of[a];
    const std::uint32_t cx = ca % nx, cy = ca / nx;
    // How many cells the search reaches each way: one for two binned discs (h covers them), more
    // for a disc out of the grid.
    std::int64_t kx = 1, ky = 1;
    if (a_big) {
      const double reach = model.radius[a] + r_cell + std::max(cutoff, 0.0);
      kx = static_cast<std::int64_t>(std::min(std::ceil(reach / hx), static_cast<double>(nx)));
      ky = static_cast<std::int64_t>(std::min(std::ceil(reach / h), static_cast<double>(ny)));
    }
    // Neighbour columns, each once: all of them when a periodic grid is narrower than the search.
    columns.clear();
    const auto x_cells = static_cast<std::int64_t>(nx);
    if (width > 0.0 && 2 * kx + 1 >= x_cells) {
      for (std::uint32_t col = 0; col < nx; ++col)
        columns.push_back(col);
    } else {
      for (std::int64_t c = static_cast<std::int64_t>(cx) - kx; c <= cx + kx; ++c) {
        if (width > 0.0) {
          columns.push_back(static_cast<std::uint32_t>((c + x_cells) % x_cells));
        } else if (c >= 0 && c < x_cells) {
          columns.push_back(static_cast<std::uint32_t>(c));
        }
      }
    }
    const auto row_lo = static_cast<std::uint32_t>(std::max<std::int64_t>(cy - ky, 0));
    const auto row_hi = static_cast<std::uint32_t>(std::min<std::int64_t>(cy + ky, ny - 1));
    auto test = [&](std::uint32_t b) {
      Vec2 n;
      if (detail::disc_gap(position[a], model.radius[a], position[b], model.radius[b], width, &n) <
          cutoff) {
        near.push_back(b);
      }
    };
    for (std::uint32_t row = row_lo; row <= row_hi; ++row) {
      for (std::uint32_t col : columns) {
        const std::uint32_t c = row * nx + col;
        for (std::uint32_t s = cells.cell_start[c]; s < cells.cell_start[c + 1]; ++s) {
          const std::uint32_t b = cells.body_of[s];
          if (b > a) test(b);
        }
      }
    }
    for (std::uint32_t b : big) {
      if (b > a) test(b);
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
