// Cell-list broad phase (docs/theory.md section 5): O(N) per step. Private to the engine
// (qs::deepest_overlap asks it for the other layers).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "qs/types.h"

namespace qs {

// A candidate pair: disc a and disc b (b > a), or disc a and wall (b = wall_flag | w).
struct CandidatePair {
  std::uint32_t a = 0;
  std::uint32_t b = 0;
};

// Reusable buffers of the cell list.
struct CellList {
  std::vector<std::uint32_t> cell_start;  // (cells + 1) offsets into body_of
  std::vector<std::uint32_t> body_of;     // discs sorted by cell
  std::vector<std::uint32_t> cell_of;     // cell of each disc
  std::vector<std::uint32_t> scratch;     // one disc's neighbours, sorted before output
  std::vector<std::uint32_t> big;         // discs left out of the grid (ascending)
  std::vector<std::uint32_t> columns;     // one disc's neighbour columns
};

// At most this many discs are left out of the grid, each more than half the largest radius while
// every other disc is at most half of it; with more, every disc is binned by the largest radius.
inline constexpr std::size_t max_big_discs = 16;

// Appends to `out`, in ascending (a, b) order with walls after discs for each a, every pair whose
// gap is below `cutoff` (length). Periodic x uses the minimum image.
void find_candidates(const Model& model, std::span<const Vec2> position, double cutoff,
                     CellList& cells, std::vector<CandidatePair>& out);

// The same set by testing every pair: the oracle for tests.
void find_candidates_brute_force(const Model& model, std::span<const Vec2> position, double cutoff,
                                 std::vector<CandidatePair>& out);

}  // namespace qs
