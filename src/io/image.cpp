#include "io/image.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "text/files.h"

namespace qs::io {
namespace {

struct Rgb {
  double r, g, b;
};

constexpr Rgb sand{0.87, 0.74, 0.52};
constexpr Rgb wall_grey{0.55, 0.55, 0.58};

// Five stops of matplotlib's viridis, linearly interpolated: ordered, readable in grey scale.
Rgb colour_map(double t) {
  static constexpr Rgb stops[5] = {{0.267, 0.005, 0.329},
                                   {0.229, 0.322, 0.546},
                                   {0.128, 0.567, 0.551},
                                   {0.369, 0.789, 0.383},
                                   {0.993, 0.906, 0.144}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int k = std::min(3, static_cast<int>(t));
  const double f = t - k;
  const Rgb& a = stops[k];
  const Rgb& b = stops[k + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

// The part of the view rectangle on the solid side of a half plane (Sutherland-Hodgman).
std::vector<Vec2> clip_solid(const std::array<double, 4>& view, const WallDef& wall) {
  const std::vector<Vec2> box = {
      {view[0], view[1]}, {view[2], view[1]}, {view[2], view[3]}, {view[0], view[3]}};
  auto side = [&](Vec2 p) { return dot(p - wall.point, wall.normal); };
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < box.size(); ++i) {
    const Vec2 a = box[i];
    const Vec2 b = box[(i + 1) % box.size()];
    const double sa = side(a), sb = side(b);
    if (sa <= 0.0) out.push_back(a);
    if ((sa < 0.0) != (sb < 0.0) && sa != sb) out.push_back(a + (sa / (sa - sb)) * (b - a));
  }
  return out;
}

// cairo's PNG writer calls this with each chunk of the encoded file.
cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string image_file_name(std::uint64_t index) {
  char name[64];
  std::snprintf(name, sizeof name, "images/image_%06llu.png",
                static_cast<unsigned long long>(index));
  return name;
}

std::array<double, 4> automatic_view(const World& world) {
  const Model& model = world.model();
  const State& state = world.state();
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (std::size_t i = 0; i < model.disc_count(); ++i) {
    const double r = model.radius[i];
    x0 = std::min(x0, state.position[i].x - r);
    x1 = std::max(x1, state.position[i].x + r);
    y0 = std::min(y0, state.position[i].y - r);
    y1 = std::max(y1, state.position[i].y + r);
  }
  for (const WallDef& w : model.walls) {
    if (w.shape != WallShape::segment) continue;
    for (const Vec2 p : {w.point, w.end}) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  }
  if (model.def.periodic_x) {
    x0 = model.def.x_min;
    x1 = model.def.x_max;
  }
  const double margin = 0.05 * std::max(x1 - x0, y1 - y0) + 1e-9;
  return {x0 - margin, y0 - margin, x1 + margin, y1 + margin};
}

void write_png(const std::filesystem::path& path, const World& world, ImageField field,
               int width_pixels, const std::array<double, 4>& view) {
  const Model& model = world.model();
  const State& state = world.state();
  const std::size_t n = model.disc_count();
  const double scale = width_pixels / (view[2] - view[0]);
  const int height =
      std::clamp(static_cast<int>(std::lround((view[3] - view[1]) * scale)), 16, 8192);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_pixels, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  // World coordinates, y up.
  cairo_save(cr);
  cairo_translate(cr, 0.0, height);
  cairo_scale(cr, scale, -scale);
  cairo_translate(cr, -view[0], -view[1]);
  const double pixel = 1.0 / scale;

  cairo_set_source_rgb(cr, wall_grey.r, wall_grey.g, wall_grey.b);
  for (const WallDef& w : model.walls) {
    if (w.shape == WallShape::half_plane) {
      const std::vector<Vec2> solid = clip_solid(view, w);
      if (solid.size() < 3) continue;
      cairo_move_to(cr, solid[0].x, solid[0].y);
      for (std::size_t k = 1; k < solid.size(); ++k)
        cairo_line_to(cr, solid[k].x, solid[k].y);
      cairo_close_path(cr);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, 3.0 * pixel);
      cairo_move_to(cr, w.point.x, w.point.y);
      cairo_line_to(cr, w.end.x, w.end.y);
      cairo_stroke(cr);
    }
  }

  // Per-disc value of the field.
  std::vector<double> value(n, 0.0);
  const std::size_t solved = world.solved_contact_count();
  double max_force = 0.0;
  for (std::size_t k = 0; k < solved; ++k) {
    const ContactMemory& mem = state.contacts[k];
    max_force = std::max(max_force, std::abs(mem.normal_force));
    if (field == ImageField::bonds) {
      value[mem.a] += mem.bonded;
      if (!mem.with_wall()) value[mem.b] += mem.bonded;
    } else if (field == ImageField::force) {
      value[mem.a] += std::abs(mem.normal_force);
      if (!mem.with_wall()) value[mem.b] += std::abs(mem.normal_force);
    }
  }
  if (field == ImageField::velocity) {
    for (std::size_t i = 0; i < n; ++i)
      value[i] = length(state.velocity[i]);
  }
  double max_value = 0.0;
  for (const double v : value)
    max_value = std::max(max_value, v);

  for (std::size_t i = 0; i < n; ++i) {
    Rgb c = sand;
    if (field == ImageField::bonds) {
      if (value[i] > 0.0) c = colour_map(0.15 + 0.85 * std::min(1.0, value[i] / 6.0));
    } else if (field != ImageField::plain) {
      c = colour_map(max_value > 0.0 ? value[i] / max_value : 0.0);
    }
    const Vec2 p = state.position[i];
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x, p.y, model.radius[i], 0.0, 2.0 * std::numbers::pi);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.25, 0.18, 0.10);
    cairo_set_line_width(cr, std::min(1.0 * pixel, 0.1 * model.radius[i]));
    cairo_stroke(cr);
    // A radius line shows rotation.
    cairo_move_to(cr, p.x, p.y);
    cairo_line_to(cr, p.x + model.radius[i] * std::cos(state.angle[i]),
                  p.y + model.radius[i] * std::sin(state.angle[i]));
    cairo_stroke(cr);
  }

  // Bonds (field bonds) or force chains (field force) as lines between centres.
  if (field == ImageField::bonds || field == ImageField::force) {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (std::size_t k = 0; k < solved; ++k) {
      const ContactMemory& mem = state.contacts[k];
      double w = 0.0;
      if (field == ImageField::bonds && mem.bonded) w = 2.0 * pixel;
      if (field == ImageField::force && max_force > 0.0 && mem.normal_force > 0.0) {
        w = 0.5 * model.radius[mem.a] * mem.normal_force / max_force;
      }
      if (w <= 0.0) continue;
      const SolvedContact contact = world.solved_contact(k);
      const Vec2 a = state.position[mem.a];
      const Vec2 b = a + contact.reach * contact.normal;
      cairo_set_source_rgb(cr, field == ImageField::bonds ? 0.75 : 0.1, 0.1, 0.1);
      cairo_set_line_width(cr, w);
      cairo_move_to(cr, a.x, a.y);
      cairo_line_to(cr, b.x, b.y);
      cairo_stroke(cr);
    }
  }
  cairo_restore(cr);

  char caption[160];
  static const char* const names[] = {"bonds per disc", "contact force", "speed", "plain"};
  std::snprintf(caption, sizeof caption, "t = %.4g   step %llu   %zu discs   colour: %s (max %.3g)",
                state.time, static_cast<unsigned long long>(state.step), n,
                names[static_cast<int>(field)], max_value);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13.0);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_move_to(cr, 8.0, 18.0);
  cairo_show_text(cr, caption);

  cairo_destroy(cr);
  // Encoded in memory, then written by the one atomic writer (text/files.h).
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append_bytes, &png);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + path.string() + ": " +
                             cairo_status_to_string(status));
  }
  text::write_file_atomic(path, png);
}

}  // namespace qs::io
