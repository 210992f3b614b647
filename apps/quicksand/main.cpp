// quicksand command line. For now: `quicksand demo [--out DIR] [--discs N] [--seed S]` settles a
// polydisperse pile in a box and writes its final state (CSV), a time series (CSV) and a picture
// (SVG).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "qs/world.h"

namespace {

int usage(std::FILE* f) {
  std::fputs(
      "usage: quicksand demo [--out DIR] [--discs N] [--seed S]\n"
      "  Settles N polydisperse discs (radii uniform in [0.4, 0.6]) in a box under gravity and\n"
      "  writes DIR/final.csv, DIR/series.csv and DIR/pile.svg (default DIR: out/demo).\n",
      f);
  return f == stdout ? 0 : 2;
}

bool parse_int(std::string_view s, long& out) {
  char* end = nullptr;
  const std::string str(s);
  out = std::strtol(str.c_str(), &end, 10);
  return end != nullptr && *end == '\0' && !str.empty();
}

int run_demo(const std::filesystem::path& out, int discs, std::uint64_t seed) {
  qs::WorldDef def;
  def.material.friction = 0.3;
  def.solver.dt = 0.01;
  def.solver.tolerance = 1e-4;
  def.solver.seed = seed;
  qs::World world(def);
  const double width = 20.0;
  world.add_wall({qs::WallShape::half_plane, {0.0, 0.0}, {0.0, 1.0}, {}});
  world.add_wall({qs::WallShape::half_plane, {0.0, 0.0}, {1.0, 0.0}, {}});
  world.add_wall({qs::WallShape::half_plane, {width, 0.0}, {-1.0, 0.0}, {}});
  qs::Rng rng(qs::derive_seed(seed, 1));
  const int per_row = static_cast<int>(width / 1.3);
  for (int i = 0; i < discs; ++i) {
    qs::DiscDef d;
    d.radius = rng.uniform(0.4, 0.6);
    d.position = {0.65 + 1.3 * (i % per_row) + rng.uniform(-0.04, 0.04),
                  0.65 + 1.3 * (i / per_row)};
    world.add_disc(d);
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "quicksand: cannot create output folder %s: %s\n", out.c_str(),
                 ec.message().c_str());
    return 1;
  }
  std::ofstream series(out / "series.csv");
  series << "time,step,kinetic_energy,contacts,closed,sweeps,residual,max_overlap\n";
  const int steps = 2000;
  for (int s = 0; s < steps; ++s) {
    world.step();
    const qs::StepStats& st = world.last_stats();
    if (s % 10 == 0 || s == steps - 1) {
      series << world.state().time << ',' << world.state().step << ',' << st.kinetic_energy << ','
             << st.candidates << ',' << st.closed << ',' << st.sweeps << ',' << st.residual << ','
             << st.max_overlap << '\n';
    }
  }
  std::ofstream final_state(out / "final.csv");
  final_state << "x,y,r,vx,vy,omega\n";
  const qs::State& state = world.state();
  for (std::size_t i = 0; i < world.model().disc_count(); ++i) {
    final_state << state.position[i].x << ',' << state.position[i].y << ','
                << world.model().radius[i] << ',' << state.velocity[i].x << ','
                << state.velocity[i].y << ',' << state.angular_velocity[i] << '\n';
  }
  double top = 0.0;
  for (std::size_t i = 0; i < world.model().disc_count(); ++i) {
    top = std::max(top, state.position[i].y + world.model().radius[i]);
  }
  std::ofstream svg(out / "pile.svg");
  const double scale = 20.0;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width * scale << "' height='"
      << (top + 1.0) * scale << "'>\n<rect width='100%' height='100%' fill='white'/>\n";
  for (std::size_t i = 0; i < world.model().disc_count(); ++i) {
    svg << "<circle cx='" << state.position[i].x * scale << "' cy='"
        << (top + 1.0 - state.position[i].y) * scale << "' r='" << world.model().radius[i] * scale
        << "' fill='#c8a165' stroke='#5a4020' stroke-width='1'/>\n";
  }
  svg << "</svg>\n";
  const auto loads = world.wall_loads();
  double weight = 0.0;
  for (double m : world.model().mass)
    weight += m;
  std::printf("demo: %d discs, t = %.2f, kinetic energy %.3g, floor force / weight %.5f\n", discs,
              state.time, world.last_stats().kinetic_energy, -loads[0].force.y / weight);
  std::printf("demo: wrote %s/{final.csv,series.csv,pile.svg}\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage(stderr);
  const std::string_view command = argv[1];
  if (command == "--help" || command == "-h") return usage(stdout);
  if (command != "demo") {
    std::fprintf(stderr, "quicksand: unknown command '%s' (expected: demo)\n", argv[1]);
    return 2;
  }
  std::filesystem::path out = "out/demo";
  long discs = 400, seed = 1;
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "quicksand demo: option '%s' needs a value\n", argv[i]);
      return 2;
    }
    const std::string_view value = argv[++i];
    if (arg == "--out") {
      out = std::string(value);
    } else if (arg == "--discs") {
      if (!parse_int(value, discs) || discs < 1 || discs > 1000000) {
        std::fprintf(stderr, "quicksand demo: --discs expects an integer in [1, 1e6], got '%s'\n",
                     argv[i]);
        return 2;
      }
    } else if (arg == "--seed") {
      if (!parse_int(value, seed) || seed < 0) {
        std::fprintf(stderr, "quicksand demo: --seed expects a non-negative integer, got '%s'\n",
                     argv[i]);
        return 2;
      }
    } else {
      std::fprintf(stderr, "quicksand demo: unknown option '%s'\n", argv[i - 1]);
      return 2;
    }
  }
  return run_demo(out, static_cast<int>(discs), static_cast<std::uint64_t>(seed));
}
