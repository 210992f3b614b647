// Packing the rows for the fast kernels and writing their results back (src/engine/fast_rows.h).
#include "fast_rows.h"

namespace qs::detail {

Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

void pack(std::span<const ContactRow> rows, std::span<const BodyVelocity> velocity,
          std::span<const std::uint32_t> map, bool rolling, Workspace& ws) {
  const std::size_t discs = velocity.size() - 1;  // the last slot is the shared static one
  clear_for(ws.rows, rows.size());
  ws.rows.resize(rows.size());
  if (rolling) {
    clear_for(ws.rolling, rows.size());
    ws.rolling.resize(rows.size());
  }
  std::size_t private_slots = 0;  // the infinite-mass sides, each of which gets a slot
  for (const ContactRow& r : rows)
    private_slots += (r.wa == 0.0 && r.ia == 0.0) + (r.wb == 0.0 && r.ib == 0.0);
  clear_for(ws.bodies, discs + private_slots);
  for (std::size_t i = 0; i < discs; ++i)
    ws.bodies.push_back({velocity[i].v.x, velocity[i].v.y, velocity[i].w, 0.0});
  auto slot = [&](std::uint32_t body, double w, double i) -> std::uint32_t {
    if (w != 0.0 || i != 0.0) return body;
    const BodyVelocity& v = velocity[body];
    ws.bodies.push_back({v.v.x, v.v.y, v.w, 0.0});
    return static_cast<std::uint32_t>(ws.bodies.size() - 1);
  };
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ContactRow& r = rows[map.empty() ? k : map[k]];
    FastRow& f = ws.rows[k];
    f.a = slot(r.a, r.wa, r.ia);
    f.b = slot(r.b, r.wb, r.ib);
    f.nx = r.n.x;
    f.ny = r.n.y;
    f.bias = r.bias;
    f.ra = r.ra;
    f.rb = r.rb;
    f.wa = r.wa;
    f.wb = r.wb;
    f.ia = r.ia;
    f.ib = r.ib;
    f.kn = r.kn;
    f.kt = r.kt;
    f.shift = r.shift;
    f.rn = r.rn;
    f.rt = r.rt;
    if (rolling) ws.rolling[k] = {r.kr, r.rolling_arm, r.m, r.rolling_shift};
  }
}

void unpack(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
            std::span<const std::uint32_t> map, bool rolling, const Workspace& ws) {
  const std::size_t discs = velocity.size() - 1;
  for (std::size_t i = 0; i < discs; ++i)
    velocity[i] = {{ws.bodies[i].vx, ws.bodies[i].vy}, ws.bodies[i].w};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ContactRow& r = rows[map.empty() ? k : map[k]];
    r.rn = ws.rows[k].rn;
    r.rt = ws.rows[k].rt;
    if (rolling) r.m = ws.rolling[k].m;
  }
}

void release_large(Workspace& ws) {
  auto release = [](auto& buffer) {
    using Buffer = std::remove_reference_t<decltype(buffer)>;
    if (buffer.capacity() * sizeof(typename Buffer::value_type) > release_above)
      Buffer().swap(buffer);
  };
  release(ws.rows);
  release(ws.rolling);
  release(ws.bodies);
}

bool converged(const SolverSettings& s, int sweep, const SweepSums& sums, SolveResult& result) {
  result.sweeps = sweep;
  result.residual = sums.force > 0.0 ? sums.change / sums.force : (sums.change > 0.0 ? 1.0 : 0.0);
  result.max_velocity_correction = sums.correction;
  return sweep >= s.min_sweeps && result.residual <= s.tolerance &&
         (s.velocity_tolerance <= 0.0 || sums.correction <= s.velocity_tolerance);
}

}  // namespace qs::detail
