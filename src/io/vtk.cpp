#include "io/vtk.h"

#include <cstdio>
#include <cstdlib>

#include "io/error.h"
#include "text/files.h"
#include "text/numbers.h"

namespace qs::io {
namespace {

// Appends values separated by spaces, a line break every 6 (keeps lines short for diff tools).
template <class T, class F>
void append_values(std::string& out, std::size_t count, F&& value_of) {
  for (std::size_t i = 0; i < count; ++i) {
    out += (i % 6 == 0) ? (i == 0 ? "" : "\n") : " ";
    text::append_number(out, static_cast<T>(value_of(i)));
  }
  out += '\n';
}

void open_array(std::string& out, const char* type, const char* name, int components) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\" Name=\"";
  out += name;
  out += "\"";
  if (components > 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  out += " format=\"ascii\">\n";
}

void close_array(std::string& out) {
  out += "        </DataArray>\n";
}

void append_header(std::string& out, std::size_t points, std::size_t verts, std::size_t lines) {
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n";
  out += "  <PolyData>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(points) + "\" NumberOfVerts=\"" +
         std::to_string(verts) + "\" NumberOfLines=\"" + std::to_string(lines) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
}

void append_footer(std::string& out) {
  out += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

void append_points(std::string& out, const std::vector<Vec2>& points) {
  out += "      <Points>\n";
  open_array(out, "Float64", "Points", 3);
  append_values<double>(out, 3 * points.size(), [&](std::size_t k) {
    const Vec2& p = points[k / 3];
    return k % 3 == 0 ? p.x : k % 3 == 1 ? p.y : 0.0;
  });
  close_array(out);
  out += "      </Points>\n";
}

// Cells of `per_cell` consecutive points each (verts: 1, lines: 2).
void append_cells(std::string& out, const char* tag, std::size_t cells, std::size_t per_cell) {
  out += std::string("      <") + tag + ">\n";
  open_array(out, "Int64", "connectivity", 1);
  append_values<std::int64_t>(out, cells * per_cell, [](std::size_t k) { return k; });
  close_array(out);
  open_array(out, "Int64", "offsets", 1);
  append_values<std::int64_t>(out, cells, [&](std::size_t k) { return (k + 1) * per_cell; });
  close_array(out);
  out += std::string("      </") + tag + ">\n";
}

}  // namespace

std::string particles_vtp(const World& world) {
  const Model& model = world.model();
  const State& state = world.state();
  const std::size_t n = model.disc_count();
  std::vector<int> coordination(n, 0);
  std::vector<int> bonds(n, 0);
  for (std::size_t k = 0; k < world.solved_contact_count(); ++k) {
    const ContactMemory& mem = state.contacts[k];
    const int closed = world.solved_contact(k).active ? 1 : 0;
    coordination[mem.a] += closed;
    bonds[mem.a] += mem.bonded;
    if (!mem.with_wall()) {
      coordination[mem.b] += closed;
      bonds[mem.b] += mem.bonded;
    }
  }
  std::string out;
  out.reserve(n * 160 + 1024);
  append_header(out, n, n, 0);
  out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  open_array(out, "Float64", "radius", 1);
  append_values<double>(out, n, [&](std::size_t i) { return model.radius[i]; });
  close_array(out);
  open_array(out, "Float64", "velocity", 3);
  append_values<double>(out, 3 * n, [&](std::size_t k) {
    const Vec2& v = state.velocity[k / 3];
    return k % 3 == 0 ? v.x : k % 3 == 1 ? v.y : 0.0;
  });
  close_array(out);
  open_array(out, "Float64", "angular_velocity", 1);
  append_values<double>(out, n, [&](std::size_t i) { return state.angular_velocity[i]; });
  close_array(out);
  open_array(out, "Int32", "coordination", 1);
  append_values<std::int64_t>(out, n, [&](std::size_t i) { return coordination[i]; });
  close_array(out);
  open_array(out, "Int32", "bonds", 1);
  append_values<std::int64_t>(out, n, [&](std::size_t i) { return bonds[i]; });
  close_array(out);
  open_array(out, "Int32", "id", 1);
  append_values<std::int64_t>(out, n, [](std::size_t i) { return i; });
  close_array(out);
  open_array(out, "UInt8", "dynamic", 1);
  append_values<std::int64_t>(out, n,
                              [&](std::size_t i) { return model.motion[i] == Motion::dynamic; });
  close_array(out);
  out += "      </PointData>\n";
  append_points(out, state.position);
  append_cells(out, "Verts", n, 1);
  append_footer(out);
  return out;
}

std::string contacts_vtp(const World& world) {
  const State& state = world.state();
  const std::vector<ContactMemory>& contacts = state.contacts;
  std::vector<std::size_t> shown;
  std::vector<SolvedContact> solved;
  for (std::size_t k = 0; k < world.solved_contact_count(); ++k) {
    const ContactMemory& c = contacts[k];
    if (c.normal_force != 0.0 || c.tangential_force != 0.0 || c.bonded) {
      shown.push_back(k);
      solved.push_back(world.solved_contact(k));
    }
  }
  std::vector<Vec2> points;
  points.reserve(2 * shown.size());
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const Vec2 a = state.position[contacts[shown[i]].a];
    // Along the normal, so periodic images and walls need no special case.
    points.push_back(a);
    points.push_back(a + solved[i].reach * solved[i].normal);
  }
  std::string out;
  out.reserve(shown.size() * 200 + 1024);
  append_header(out, points.size(), 0, shown.size());
  out += "      <CellData Scalars=\"normal_force\">\n";
  open_array(out, "Float64", "normal_force", 1);
  append_values<double>(out, shown.size(),
                        [&](std::size_t i) { return contacts[shown[i]].normal_force; });
  close_array(out);
  open_array(out, "Float64", "tangential_force", 1);
  append_values<double>(out, shown.size(),
                        [&](std::size_t i) { return contacts[shown[i]].tangential_force; });
  close_array(out);
  open_array(out, "Float64", "rolling_torque", 1);
  append_values<double>(out, shown.size(),
                        [&](std::size_t i) { return contacts[shown[i]].rolling_torque; });
  close_array(out);
  open_array(out, "UInt8", "bonded", 1);
  append_values<std::int64_t>(out, shown.size(),
                              [&](std::size_t i) { return contacts[shown[i]].bonded; });
  close_array(out);
  open_array(out, "Float64", "gap", 1);
  append_values<double>(out, shown.size(), [&](std::size_t i) { return solved[i].gap; });
  close_array(out);
  open_array(out, "Int64", "a", 1);
  append_values<std::int64_t>(out, shown.size(),
                              [&](std::size_t i) { return contacts[shown[i]].a; });
  close_array(out);
  open_array(out, "Int64", "b", 1);
  append_values<std::int64_t>(out, shown.size(), [&](std::size_t i) {
    const ContactMemory& c = contacts[shown[i]];
    const auto wall = static_cast<std::int64_t>(c.b & ~ContactMemory::wall_flag);
    return c.with_wall() ? -1 - wall : static_cast<std::int64_t>(c.b);
  });
  close_array(out);
  out += "      </CellData>\n";
  append_points(out, points);
  append_cells(out, "Lines", shown.size(), 2);
  append_footer(out);
  return out;
}

std::string particles_frame_name(std::size_t index) {
  char name[64];
  std::snprintf(name, sizeof name, "frames/particles_%06zu.vtp", index);
  return name;
}

std::string contacts_frame_name(std::size_t index) {
  char name[64];
  std::snprintf(name, sizeof name, "frames/contacts_%06zu.vtp", index);
  return name;
}

std::string pvd_collection(const std::vector<FrameRecord>& frames) {
  std::string out = "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n";
  out += "  <Collection>\n";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::string time;
    text::append_number(time, frames[i].time);
    out += "    <DataSet timestep=\"" + time + "\" part=\"0\" file=\"" + particles_frame_name(i) +
           "\"/>\n";
    out += "    <DataSet timestep=\"" + time + "\" part=\"1\" file=\"" + contacts_frame_name(i) +
           "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

void write_frame(const std::filesystem::path& folder, const World& world,
                 std::vector<FrameRecord>& frames) {
  const std::size_t index = frames.size();
  text::write_file_atomic(folder / particles_frame_name(index), particles_vtp(world));
  text::write_file_atomic(folder / contacts_frame_name(index), contacts_vtp(world));
  frames.push_back({world.state().step, world.state().time});
  text::write_file_atomic(folder / "series.pvd", pvd_collection(frames));
}

bool output_due(double interval, double& next, double t, bool offered, bool last, double written) {
  if (interval <= 0.0) return false;
  if (!((offered && t >= next) || (last && written < t))) return false;
  while (next <= t)
    next += interval;
  return true;
}

void trim_frames(const std::filesystem::path& folder, const std::vector<FrameRecord>& kept) {
  std::error_code ec;
  for (std::size_t i = kept.size();; ++i) {
    const bool a = std::filesystem::remove(folder / particles_frame_name(i), ec);
    const bool b = std::filesystem::remove(folder / contacts_frame_name(i), ec);
    if (!a && !b) break;
  }
  text::write_file_atomic(folder / "series.pvd", pvd_collection(kept));
}

std::map<std::string, std::vector<double>> read_vtp_arrays(std::string_view text,
                                                           const std::string& name) {
  if (text.find("<VTKFile type=\"PolyData\"") == std::string_view::npos) {
    throw InputError(name + ": not a VTK PolyData file");
  }
  std::map<std::string, std::vector<double>> arrays;
  std::size_t at = 0;
  while ((at = text.find("<DataArray ", at)) != std::string_view::npos) {
    const std::size_t tag_end = text.find('>', at);
    const std::size_t key = text.find("Name=\"", at);
    if (tag_end == std::string_view::npos || key == std::string_view::npos || key > tag_end) {
      throw InputError(name + ": a DataArray without a name");
    }
    const std::size_t key_end = text.find('"', key + 6);
    const std::string array_name(text.substr(key + 6, key_end - key - 6));
    const std::size_t end = text.find("</DataArray>", tag_end);
    if (end == std::string_view::npos)
      throw InputError(name + ": DataArray '" + array_name + "' is not closed");
    std::vector<double>& values = arrays[array_name];
    const std::string body(text.substr(tag_end + 1, end - tag_end - 1));
    const char* p = body.c_str();
    while (true) {
      char* next = nullptr;
      const double v = std::strtod(p, &next);
      if (next == p) break;
      values.push_back(v);
      p = next;
    }
    for (; *p != '\0'; ++p) {
      if (*p != ' ' && *p != '\n' && *p != '\t' && *p != '\r') {
        throw InputError(name + ": DataArray '" + array_name +
                         "' holds a value that is not a number");
      }
    }
    at = end;
  }
  return arrays;
}

}  // namespace qs::io
