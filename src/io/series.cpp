#include "io/series.h"

#include "text/csv.h"
#include "text/numbers.h"

namespace qs::io {

std::string series_header(const Scene& scene) {
  std::string out =
      "time,step,kinetic_energy,contacts,candidates,bonds,sweeps,residual,max_overlap";
  for (const BodySpec& b : scene.bodies) {
    for (const char* column : {".x", ".y", ".vx", ".vy", ".omega"})
      out += "," + text::csv_field(b.name + column);
  }
  return out + "\n";
}

std::string series_row(const World& world, const StepStats& stats, const Scene& scene,
                       const std::vector<int>& body_index) {
  const State& state = world.state();
  std::string out;
  auto field = [&out](auto value) {
    if (!out.empty()) out += ',';
    text::append_number(out, value);
  };
  field(state.time);
  field(state.step);
  field(stats.kinetic_energy);
  field(stats.closed);
  field(stats.candidates);
  field(static_cast<std::uint64_t>(count_bonds(state)));
  field(stats.sweeps);
  field(stats.residual);
  field(stats.max_overlap);
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    const auto i = static_cast<std::size_t>(body_index[k]);
    field(state.position[i].x);
    field(state.position[i].y);
    field(state.velocity[i].x);
    field(state.velocity[i].y);
    field(state.angular_velocity[i]);
  }
  return out + "\n";
}

}  // namespace qs::io
