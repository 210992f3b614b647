// Greedy graph colouring of the contact rows (src/engine/colouring.h), for the coloured kernel as
// a whole and for the domain kernel list by list.
#include "colouring.h"

#include <algorithm>
#include <bit>

namespace qs::detail {
namespace {

// True for a side of a row that can move: a disc (index below `discs`; the shared static slot is
// `discs`) of finite mass or inertia (prescribed discs have neither).
inline bool movable(std::uint32_t body, double w, double i, std::size_t discs) {
  return body < discs && (w != 0.0 || i != 0.0);
}

// Colours the rows rows[list[i]] greedily, visiting them in a random order, and appends them to
// `out` grouped by colour, each colour in list order (a stable counting sort); begin gets the
// offset in `out` of each colour's first row, and its end. A row's movable bodies are its discs
// with finite mass; rows without a free colour among the 64 go to one last group (colour 64).
// `masks` (colours used per disc) must be zero on entry and is left zero.
void colour_list(std::span<const ContactRow> rows, std::span<const std::uint32_t> list,
                 std::size_t discs, Rng& rng, std::vector<std::uint64_t>& masks,
                 std::vector<std::uint32_t>& out, std::vector<std::uint32_t>& begin) {
  const std::size_t m = list.size();
  thread_local std::vector<std::uint32_t> order;
  thread_local std::vector<std::uint8_t> colour;
  order.resize(m);
  for (std::uint32_t i = 0; i < m; ++i)
    order[i] = i;
  shuffle(order, rng);
  colour.assign(m, 0);
  int used = 0;
  for (const std::uint32_t i : order) {
    const ContactRow& r = rows[list[i]];
    const bool ma = movable(r.a, r.wa, r.ia, discs), mb = movable(r.b, r.wb, r.ib, discs);
    const std::uint64_t busy = (ma ? masks[r.a] : 0) | (mb ? masks[r.b] : 0);
    const int c = busy == ~std::uint64_t{0} ? max_colours : std::countr_one(busy);
    colour[i] = static_cast<std::uint8_t>(c);
    if (c < max_colours) {
      if (ma) masks[r.a] |= std::uint64_t{1} << c;
      if (mb) masks[r.b] |= std::uint64_t{1} << c;
    }
    used = std::max(used, c + 1);
  }
  for (const std::uint32_t k : list) {
    if (rows[k].a < discs) masks[rows[k].a] = 0;
    if (rows[k].b < discs) masks[rows[k].b] = 0;
  }
  const std::uint32_t base = static_cast<std::uint32_t>(out.size());
  begin.assign(static_cast<std::size_t>(used) + 1, 0);
  for (std::size_t i = 0; i < m; ++i)
    ++begin[colour[i] + 1u];
  for (int c = 0; c < used; ++c)
    begin[c + 1] += begin[c];
  for (std::uint32_t& x : begin)
    x += base;
  std::vector<std::uint32_t> next(begin.begin(), begin.end() - 1);
  out.resize(base + m);
  for (std::size_t i = 0; i < m; ++i)
    out[next[colour[i]]++] = list[i];
}

}  // namespace

void colour_rows(std::span<const ContactRow> rows, std::size_t bodies, Rng& rng, Workspace& ws) {
  const std::size_t n = rows.size();
  ws.masks.assign(bodies, 0);
  std::vector<std::uint32_t> all(n);
  for (std::uint32_t k = 0; k < n; ++k)
    all[k] = k;
  ws.order.clear();
  colour_list(rows, all, bodies - 1, rng, ws.masks, ws.order, ws.begin);
  const std::size_t used = ws.begin.size() - 1;
  ws.blocks.assign(used + 1, 0);
  for (std::size_t c = 0; c < used; ++c) {
    const std::uint32_t size = ws.begin[c + 1] - ws.begin[c];
    ws.blocks[c + 1] = ws.blocks[c] + (size + rows_per_block - 1) / rows_per_block;
  }
  ws.block_sums.assign(2 * static_cast<std::size_t>(ws.blocks[used]), SweepSums{});
}

DomainPlan& domain_workspace() {
  thread_local DomainPlan p;
  return p;
}

namespace {

// The cost of a row in a sweep, in quarters of an idle row's: a row that carries a force, is
// cohesive or starts closed is visited in full (2.25 times the cost of a row skipped after reading
// V_n, measured on settle2d_jitter_4000; docs/decisions/0013-performance-levers.md).
std::uint64_t row_cost(const ContactRow& r) {
  const bool busy = r.rn != 0.0 || r.rt != 0.0 || r.m != 0.0 || r.shift != 0.0 || r.gap <= 0.0;
  return busy ? 9 : 4;
}

}  // namespace

void plan_domains(std::span<const ContactRow> rows, std::size_t discs, int domains, Rng& rng,
                  DomainPlan& plan) {
  const std::size_t n = rows.size();
  const std::size_t lists = 2 * static_cast<std::size_t>(domains) + 1;
  // Domain d takes the rows (in memory order) from the first whose preceding cost reaches d /
  // domains of the total; owner[disc] = the domain of the first row it is the first movable body
  // of; discs that are no row's first body join the domain of the disc before.
  std::uint64_t total = 0;
  for (const ContactRow& r : rows)
    total += row_cost(r);
  static thread_local std::vector<std::int32_t> owner;
  owner.assign(discs, -1);
  std::uint64_t before = 0;
  std::int32_t d = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const ContactRow& r = rows[k];
    while (d + 1 < domains && before * static_cast<std::uint64_t>(domains) >=
                                  total * static_cast<std::uint64_t>(d + 1))
      ++d;
    before += row_cost(r);
    const std::uint32_t a = movable(r.a, r.wa, r.ia, discs) ? r.a : r.b;
    if (a < discs && owner[a] < 0) owner[a] = d;
  }
  std::int32_t last = 0;
  for (std::size_t i = 0; i < discs; ++i) {
    if (owner[i] < 0)
      owner[i] = last;
    else
      last = owner[i];
  }
  // A row whose movable bodies all lie in one domain is interior to it; the others (between
  // domains, or without a movable body) are the boundary, the last list. An interior row that
  // moves a disc of a boundary row is shallow (list d), any other deep (list domains + d).
  const auto boundary = static_cast<std::size_t>(2 * domains);
  std::vector<std::vector<std::uint32_t>> list(lists);
  static thread_local std::vector<std::int32_t> domain_of;
  domain_of.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const ContactRow& r = rows[k];
    const std::int32_t da = movable(r.a, r.wa, r.ia, discs) ? owner[r.a] : -1;
    const std::int32_t db = movable(r.b, r.wb, r.ib, discs) ? owner[r.b] : -1;
    std::int32_t l = da >= 0 ? da : db;
    if ((da >= 0 && db >= 0 && da != db) || l < 0) l = -1;  // boundary
    domain_of[k] = l;
  }
  static thread_local std::vector<std::uint8_t> on_boundary;
  on_boundary.assign(discs, 0);
  for (std::uint32_t k = 0; k < n; ++k) {
    if (domain_of[k] >= 0) continue;
    const ContactRow& r = rows[k];
    if (movable(r.a, r.wa, r.ia, discs)) on_boundary[r.a] = 1;
    if (movable(r.b, r.wb, r.ib, discs)) on_boundary[r.b] = 1;
  }
  for (std::uint32_t k = 0; k < n; ++k) {
    const ContactRow& r = rows[k];
    const std::int32_t dk = domain_of[k];
    if (dk < 0) {
      list[boundary].push_back(k);
      continue;
    }
    const bool shallow = (movable(r.a, r.wa, r.ia, discs) && on_boundary[r.a] != 0) ||
                         (movable(r.b, r.wb, r.ib, discs) && on_boundary[r.b] != 0);
    list[static_cast<std::size_t>(shallow ? dk : domains + dk)].push_back(k);
  }
  plan.rng.clear();
  for (std::size_t l = 0; l < lists; ++l) {
    const std::uint64_t hi = rng.next_u32();
    const std::uint64_t lo = rng.next_u32();
    plan.rng.emplace_back((hi << 32) | lo);
  }
  // Each list coloured (colour_list) and packed after the ones before it.
  static thread_local std::vector<std::uint64_t> masks;
  masks.assign(discs, 0);
  plan.begin.resize(lists);
  plan.map.clear();
  plan.map.reserve(n);
  for (std::size_t l = 0; l < lists; ++l)
    colour_list(rows, list[l], discs, plan.rng[l], masks, plan.map, plan.begin[l]);
  plan.sums.assign(2 * lists, SweepSums{});
}

}  // namespace qs::detail
