#include "io/particles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "io/error.h"
#include "io/memory.h"
#include "qs/rng.h"
#include "text/numbers.h"

namespace qs::io {
namespace {

// The jamming coverage of random sequential addition of equal discs in the plane.
constexpr double random_addition_jamming = 0.547;

double draw_radius(const RadiusSpec& spec, Rng& rng) {
  return spec.min == spec.max ? spec.min : rng.uniform(spec.min, spec.max);
}

DiscDef disc_of(const ParticleBlock& block, Vec2 position, double radius) {
  DiscDef d;
  d.position = position;
  d.radius = radius;
  d.density = block.density;
  d.velocity = block.velocity;
  d.motion = block.motion;
  d.can_bond = block.can_bond;
  return d;
}

void make_lattice(const ParticleBlock& b, DiscList& out, const std::string& label) {
  Rng rng(b.seed);
  for (std::int64_t i = 0; i < b.count; ++i) {
    const double r = draw_radius(b.radius, rng);
    const double shift = b.jitter > 0.0 ? rng.uniform(-b.jitter, b.jitter) : 0.0;
    const Vec2 p{b.origin.x + b.spacing * static_cast<double>(i % b.columns) + shift,
                 b.origin.y + b.spacing * static_cast<double>(i / b.columns)};
    out.discs.push_back(disc_of(b, p, r));
    out.origin.push_back(label + " disc " + std::to_string(i));
  }
}

// Random sequential addition: each disc tries uniform positions in the box until it overlaps
// none placed so far. A uniform grid of cells 2 r_max wide finds the neighbours.
void make_box_fill(const ParticleBlock& b, DiscList& out, const std::string& label) {
  Rng rng(b.seed);
  const double x0 = b.box[0], y0 = b.box[1], x1 = b.box[2], y1 = b.box[3];
  if (x1 - x0 < 2.0 * b.radius.max || y1 - y0 < 2.0 * b.radius.max) {
    throw InputError(b.where + ": box_fill: the box is smaller than a disc of radius " +
                     text::format_number(b.radius.max));
  }
  // Random sequential addition jams at a covered fraction of 0.547 for equal discs (Hinrichsen,
  // Feder and Jossang, J. Stat. Phys. 44, 793 (1986)): a box whose area the discs would cover
  // beyond that, even at their smallest radius, cannot take them. Refused before any work.
  const double covered = static_cast<double>(b.count) * std::numbers::pi * b.radius.min *
                         b.radius.min / ((x1 - x0) * (y1 - y0));
  if (covered > random_addition_jamming) {
    char fraction[32];
    std::snprintf(fraction, sizeof fraction, "%.3g", covered);
    throw InputError(b.where + ": box_fill cannot fit " + std::to_string(b.count) +
                     " discs: at radius " + text::format_number(b.radius.min) +
                     " they would cover " + fraction + " of the box, beyond the " +
                     text::format_number(random_addition_jamming) +
                     " at which random addition jams (expected a larger box or a smaller count)");
  }
  const double cell = 2.0 * b.radius.max;
  const auto nx = static_cast<std::int64_t>(std::ceil((x1 - x0) / cell));
  const auto ny = static_cast<std::int64_t>(std::ceil((y1 - y0) / cell));
  if (nx * ny > 100'000'000) {
    throw InputError(b.where + ": box_fill: the box is too large for discs this small");
  }
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx * ny));
  std::vector<Vec2> placed_position;
  std::vector<double> placed_radius;
  auto cell_of = [&](double v, double lo, std::int64_t n) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((v - lo) / cell), 0, n - 1);
  };
  for (std::int64_t i = 0; i < b.count; ++i) {
    const double r = draw_radius(b.radius, rng);
    bool done = false;
    for (std::int64_t attempt = 0; attempt < b.max_attempts && !done; ++attempt) {
      const Vec2 p{rng.uniform(x0 + r, x1 - r), rng.uniform(y0 + r, y1 - r)};
      const std::int64_t cx = cell_of(p.x, x0, nx), cy = cell_of(p.y, y0, ny);
      bool free = true;
      for (std::int64_t gy = std::max<std::int64_t>(0, cy - 1);
           free && gy <= std::min(ny - 1, cy + 1); ++gy) {
        for (std::int64_t gx = std::max<std::int64_t>(0, cx - 1);
             free && gx <= std::min(nx - 1, cx + 1); ++gx) {
          for (const std::uint32_t j : grid[static_cast<std::size_t>(gy * nx + gx)]) {
            const Vec2 d = p - placed_position[j];
            const double reach = r + placed_radius[j];
            if (dot(d, d) < reach * reach) {
              free = false;
              break;
            }
          }
        }
      }
      if (!free) continue;
      grid[static_cast<std::size_t>(cy * nx + cx)].push_back(
          static_cast<std::uint32_t>(placed_position.size()));
      placed_position.push_back(p);
      placed_radius.push_back(r);
      out.discs.push_back(disc_of(b, p, r));
      out.origin.push_back(label + " disc " + std::to_string(i));
      done = true;
    }
    if (!done) {
      throw InputError(b.where + ": box_fill placed only " + std::to_string(i) + " of " +
                       std::to_string(b.count) + " discs (no free place found in " +
                       std::to_string(b.max_attempts) +
                       " attempts): expected a larger box or a smaller count");
    }
  }
}

// "scene.toml:12:1 [particles[0]] 'pile'": where the block is, for messages about its discs.
std::string block_label(const ParticleBlock& b, std::size_t index) {
  std::string label = b.where.empty() ? "particles[" + std::to_string(index) + "]" : b.where;
  if (!b.name.empty()) label += " '" + b.name + "'";
  return label;
}

// Discs the generated blocks and the bodies make: known before anything is made.
std::uint64_t generated_discs(const Scene& scene) {
  std::uint64_t n = scene.bodies.size();
  for (const ParticleBlock& b : scene.particles) {
    if (b.kind != ParticleKind::file) n += static_cast<std::uint64_t>(b.count);
  }
  return n;
}

}  // namespace

std::vector<DiscDef> parse_particle_text(std::string_view text, const std::string& name,
                                         std::vector<std::string>* origin) {
  std::vector<DiscDef> discs;
  std::size_t line_start = 0;
  std::size_t line_number = 0;
  static const char* const column_names[3] = {"x", "y", "r"};
  while (line_start < text.size()) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string_view::npos) line_end = text.size();
    std::string_view line = text.substr(line_start, line_end - line_start);
    ++line_number;
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const std::string place = name + ":" + std::to_string(line_number);
    double values[3] = {0, 0, 0};
    int count = 0;
    std::size_t i = 0;
    auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == ','; };
    while (true) {
      while (i < line.size() && is_space(line[i]))
        ++i;
      if (i >= line.size()) break;
      const std::size_t begin = i;
      while (i < line.size() && !is_space(line[i]))
        ++i;
      const std::string_view token = line.substr(begin, i - begin);
      const std::string where = place + ":" + std::to_string(begin + 1);
      if (count == 3) {
        throw InputError(where + ": expected 3 values 'x y r' per line, found more");
      }
      const std::optional<double> v = text::parse_double(token);
      if (!v || !std::isfinite(*v)) {
        throw InputError(where + ": expected a finite number (" + column_names[count] + "), got '" +
                         std::string(token.substr(0, 40)) + "'");
      }
      if (count == 2 && !(*v > 0.0)) {
        throw InputError(where + ": expected a radius > 0, got " + text::format_number(*v));
      }
      values[count++] = *v;
    }
    if (count != 0 && count != 3) {
      throw InputError(place + ": expected 3 values 'x y r' per line, got " +
                       std::to_string(count));
    }
    if (count == 3) {
      DiscDef d;
      d.position = {values[0], values[1]};
      d.radius = values[2];
      discs.push_back(d);
      if (origin != nullptr) origin->push_back(place);
    }
    line_start = line_end + 1;
  }
  if (discs.empty()) throw InputError(name + ": no discs found (expected lines 'x y r')");
  return discs;
}

DiscList make_discs(const Scene& scene) {
  DiscList out;
  // The memory the discs will need, checked before any is made; a particle file's lines count
  // once it is read (its text is small beside what its discs need).
  std::uint64_t expected = generated_discs(scene);
  check_memory(expected, scene.file.string());
  for (std::size_t k = 0; k < scene.particles.size(); ++k) {
    const ParticleBlock& b = scene.particles[k];
    const std::string label = block_label(b, k);
    switch (b.kind) {
      case ParticleKind::lattice:
        make_lattice(b, out, label);
        break;
      case ParticleKind::box_fill:
        make_box_fill(b, out, label);
        break;
      case ParticleKind::file: {
        std::string text;
        try {
          text = read_text_file(b.path);
        } catch (const InputError& e) {
          throw InputError(b.where + ": particles[" + std::to_string(k) + "].path: " + e.what());
        }
        expected += static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n')) + 1;
        check_memory(expected, b.path.string());
        std::vector<std::string> origin;
        std::vector<DiscDef> read = parse_particle_text(text, b.path.string(), &origin);
        for (std::size_t i = 0; i < read.size(); ++i) {
          out.discs.push_back(disc_of(b, read[i].position, read[i].radius));
          out.origin.push_back(origin[i]);
        }
        break;
      }
    }
  }
  for (const BodySpec& body : scene.bodies) {
    out.body_index.push_back(static_cast<int>(out.discs.size()));
    out.discs.push_back(body.disc);
    out.origin.push_back(body.where + " body '" + body.name + "'");
  }
  if (out.discs.size() > 0x7fffffffu) throw InputError(scene.file.string() + ": too many discs");
  return out;
}

World build_world(const Scene& scene, const DiscList& discs) {
  World world(scene.world);
  for (const WallSpec& w : scene.walls)
    world.add_wall(w.wall);
  for (const DiscDef& d : discs.discs)
    world.add_disc(d);
  State& state = world.mutable_state();
  for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
    const auto i = static_cast<std::size_t>(discs.body_index[k]);
    state.force[i] = scene.bodies[k].force;
    state.torque[i] = scene.bodies[k].torque;
  }

  const Overlap worst = deepest_overlap(world.model(), state, scene.max_initial_overlap);
  if (worst.found) {
    const bool wall = (worst.b & ContactMemory::wall_flag) != 0;
    std::string other = wall ? "walls[" + std::to_string(worst.b & ~ContactMemory::wall_flag) + "]"
                             : discs.origin[worst.b];
    // Two discs of one generated block: name the second by its number only.
    const std::string& first = discs.origin[worst.a];
    const std::size_t cut = first.rfind(" disc ");
    if (!wall && cut != std::string::npos && other.compare(0, cut + 1, first, 0, cut + 1) == 0) {
      other = other.substr(cut + 1) + " of the same block";
    }
    char amount[32];
    std::snprintf(amount, sizeof amount, "%.6g", worst.depth);
    throw InputError(discs.origin[worst.a] + ": initial overlap of " + amount + " with " + other +
                     " (expected at most world.max_initial_overlap = " +
                     text::format_number(scene.max_initial_overlap) + ")");
  }
  return world;
}

}  // namespace qs::io
