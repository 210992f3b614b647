// The plans of the coloured and the domain kernels: which rows may be swept at once because they
// share no movable body, and in which order.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "fast_rows.h"

namespace qs::detail {

constexpr std::uint32_t rows_per_block = 256;  // unit of work and of the residual's partial sums
constexpr int max_colours = 64;                // colours tracked in a 64-bit mask per body

// The coloured kernel's plan: every row coloured greedily (colour_list) in a random order drawn
// from `rng`, so the colouring, and with it the set of sweep orders, changes from step to step;
// ws.order maps each coloured row to its input row, ws.begin gives each colour's first coloured
// row (and the end), ws.blocks each colour's first block of rows_per_block rows, and
// ws.block_sums the partial sums of two sweeps. Rows that find no free colour among the 64 go to
// one last colour (max_colours) that a single thread sweeps in order.
void colour_rows(std::span<const ContactRow> rows, std::size_t bodies, Rng& rng, Workspace& ws);

// The domain kernel's plan (kernel_domains.cpp). The rows, in memory (pair-key) order, are cut
// into `domains` runs of equal estimated cost (a row that carries a force, is cohesive or starts
// closed 2.25 times one the sweep will likely skip; colouring.cpp); a domain owns the discs that
// its rows' first bodies span.
// A row whose movable bodies all belong to one domain is interior to it; any other row is a
// boundary row. An interior row that moves a disc that a boundary row moves too is shallow, any
// other interior row deep: a deep row shares no movable body with a boundary row or with another
// domain's rows. The rows are packed list by list, 2 domains + 1 lists: the shallow rows of each
// domain (list d), the deep rows of each domain (list domains + d), then the boundary rows, each
// list grouped by colour (rows of a colour share no movable body) and in memory order within a
// colour.
struct DomainPlan {
  std::vector<std::vector<std::uint32_t>> begin;  // per list: its first packed row per colour
                                                  // (and its end)
  std::vector<Rng> rng;                           // one generator per list, seeded from State::rng
  std::vector<SweepSums> sums;                    // per list, two buffers (sweep parity)
  std::vector<std::uint32_t> map;                 // packed row -> input row
};

// The calling thread's plan.
DomainPlan& domain_workspace();

// Splits, colours and orders the input rows; fills plan.map for pack().
void plan_domains(std::span<const ContactRow> rows, std::size_t discs, int domains, Rng& rng,
                  DomainPlan& plan);

}  // namespace qs::detail
