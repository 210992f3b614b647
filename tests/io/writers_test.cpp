// Writers: VTP/PVD are well-formed XML with the right counts and the state's own values, CSV rows
// match the header, a PNG is a PNG of the requested size and shows the discs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <cairo.h>

#include <cmath>

#include "io/error.h"
#include "io/image.h"
#include "io/series.h"
#include "io/vtk.h"
#include "world_fixture.h"

namespace qs::io {
namespace {

// A minimal XML check: tags balance and nest, and attributes are quoted. Returns "" when well
// formed, else what is wrong.
std::string xml_problem(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t at = 0;
  if (xml.rfind("<?xml", 0) != 0) return "no XML declaration";
  at = xml.find("?>") + 2;
  while ((at = xml.find('<', at)) != std::string::npos) {
    const std::size_t end = xml.find('>', at);
    if (end == std::string::npos) return "unterminated tag";
    const std::string tag = xml.substr(at + 1, end - at - 1);
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return "unbalanced quotes in " + tag;
    if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return "unexpected </" + tag + ">";
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find(' ')));
    }
    at = end + 1;
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

int attribute(const std::string& xml, const std::string& name) {
  const std::string key = name + "=\"";
  const std::size_t at = xml.find(key);
  if (at == std::string::npos) return -1;
  return std::stoi(xml.substr(at + key.size()));
}

// Number of values in the DataArray called `name`.
std::size_t values_in(const std::string& xml, const std::string& name) {
  const std::size_t tag = xml.find("Name=\"" + name + "\"");
  if (tag == std::string::npos) return 0;
  const std::size_t begin = xml.find('>', tag) + 1;
  const std::size_t end = xml.find("</DataArray>", begin);
  std::istringstream in(xml.substr(begin, end - begin));
  std::size_t n = 0;
  std::string token;
  while (in >> token)
    ++n;
  return n;
}

TEST(Vtp, ParticlesAreWellFormedWithOneValuePerDisc) {
  const Scene scene = test::make_scene();
  const World world = test::make_world(scene, 150);
  const std::string xml = particles_vtp(world);
  ASSERT_EQ(xml_problem(xml), "");
  const std::size_t n = world.model().disc_count();
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), static_cast<int>(n));
  EXPECT_EQ(attribute(xml, "NumberOfVerts"), static_cast<int>(n));
  for (const char* name : {"radius", "angular_velocity", "coordination", "bonds", "id", "dynamic",
                           "connectivity", "offsets"}) {
    EXPECT_EQ(values_in(xml, name), n) << name;
  }
  EXPECT_EQ(values_in(xml, "velocity"), 3 * n);
  EXPECT_EQ(values_in(xml, "Points"), 3 * n);
}

TEST(Vtp, ContactNetworkHasALinePerForceCarryingContact) {
  const Scene scene = test::make_scene();
  const World world = test::make_world(scene, 150);
  const std::string xml = contacts_vtp(world);
  ASSERT_EQ(xml_problem(xml), "");
  const int lines = attribute(xml, "NumberOfLines");
  ASSERT_GT(lines, 20);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), 2 * lines);
  for (const char* name :
       {"normal_force", "tangential_force", "rolling_torque", "bonded", "gap", "offsets"}) {
    EXPECT_EQ(values_in(xml, name), static_cast<std::size_t>(lines)) << name;
  }
  EXPECT_EQ(values_in(xml, "connectivity"), static_cast<std::size_t>(2 * lines));
  EXPECT_GT(count_bonds(world.state()), 0u);
}

// The numbers read back from a frame are the state's, bit for bit (text/numbers.h writes the
// shortest form that reads back to the same double).
TEST(Vtp, ValuesAreTheDiscsAndContactsOfTheState) {
  const Scene scene = test::make_scene();
  const World world = test::make_world(scene, 150);
  const Model& model = world.model();
  const State& state = world.state();
  const auto p = read_vtp_arrays(particles_vtp(world), "particles");
  const std::size_t n = model.disc_count();
  ASSERT_EQ(p.at("radius").size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(p.at("radius")[i], model.radius[i]) << i;
    EXPECT_EQ(p.at("Points")[3 * i], state.position[i].x) << i;
    EXPECT_EQ(p.at("Points")[3 * i + 1], state.position[i].y) << i;
    EXPECT_EQ(p.at("Points")[3 * i + 2], 0.0) << i;
    EXPECT_EQ(p.at("velocity")[3 * i + 1], state.velocity[i].y) << i;
    EXPECT_EQ(p.at("angular_velocity")[i], state.angular_velocity[i]) << i;
    EXPECT_EQ(p.at("id")[i], static_cast<double>(i));
  }
  const auto c = read_vtp_arrays(contacts_vtp(world), "contacts");
  const std::size_t lines = c.at("a").size();
  ASSERT_GT(lines, 20u);
  std::size_t k = 0, bonded = 0;
  for (std::size_t row = 0; row < world.solved_contact_count(); ++row) {
    const ContactMemory& m = state.contacts[row];
    if (m.normal_force == 0.0 && m.tangential_force == 0.0 && !m.bonded) continue;
    ASSERT_LT(k, lines);
    EXPECT_EQ(c.at("a")[k], static_cast<double>(m.a));
    const double b = m.with_wall() ? -1.0 - static_cast<double>(m.b & ~ContactMemory::wall_flag)
                                   : static_cast<double>(m.b);
    EXPECT_EQ(c.at("b")[k], b);
    EXPECT_EQ(c.at("normal_force")[k], m.normal_force);
    EXPECT_EQ(c.at("tangential_force")[k], m.tangential_force);
    EXPECT_EQ(c.at("bonded")[k], static_cast<double>(m.bonded));
    // The line starts at the centre of disc a.
    EXPECT_EQ(c.at("Points")[6 * k], state.position[m.a].x);
    EXPECT_EQ(c.at("Points")[6 * k + 1], state.position[m.a].y);
    bonded += m.bonded;
    ++k;
  }
  EXPECT_EQ(k, lines);
  EXPECT_GT(bonded, 0u);
  EXPECT_THROW(read_vtp_arrays("<VTKFile type=\"PolyData\"><DataArray Name=\"x\">1 2 oops"
                               "</DataArray></VTKFile>",
                               "bad.vtp"),
               InputError);
  EXPECT_THROW(read_vtp_arrays("not xml", "bad.vtp"), InputError);
}

TEST(Pvd, ListsEachFrameAsTwoParts) {
  const std::string xml = pvd_collection({{0, 0.0}, {10, 0.1}, {20, 0.2}});
  ASSERT_EQ(xml_problem(xml), "");
  EXPECT_NE(xml.find("timestep=\"0.1\" part=\"0\" file=\"frames/particles_000001.vtp\""),
            std::string::npos);
  EXPECT_NE(xml.find("timestep=\"0.2\" part=\"1\" file=\"frames/contacts_000002.vtp\""),
            std::string::npos);
}

TEST(Series, RowsHaveAColumnPerHeaderField) {
  const Scene scene = test::make_scene();
  const World world = test::make_world(scene, 20);
  const std::string header = series_header(scene);
  EXPECT_EQ(header.rfind("time,step,kinetic_energy,contacts,candidates,bonds,sweeps,", 0), 0u);
  EXPECT_NE(header.find(",probe.x,probe.y,probe.vx,probe.vy,probe.omega\n"), std::string::npos);
  const std::string row =
      series_row(world, world.last_stats(), scene, make_discs(scene).body_index);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ','));
  EXPECT_NE(row.find(",20,"), std::string::npos) << row;
}

TEST(Png, WritesAPngOfTheRequestedWidth) {
  const Scene scene = test::make_scene();
  const World world = test::make_world(scene, 50);
  const auto path = std::filesystem::path(testing::TempDir()) / "qs_writers_test.png";
  for (ImageField field :
       {ImageField::bonds, ImageField::force, ImageField::velocity, ImageField::plain}) {
    write_png(path, world, field, 320, automatic_view(world));
    std::ifstream in(path, std::ios::binary);
    unsigned char head[24] = {};
    in.read(reinterpret_cast<char*>(head), sizeof head);
    ASSERT_EQ(head[1], 'P');
    ASSERT_EQ(head[2], 'N');
    const unsigned width = (head[16] << 24u) | (head[17] << 16u) | (head[18] << 8u) | head[19];
    EXPECT_EQ(width, 320u);
  }
  std::filesystem::remove(path);
}

// A picture shows the discs: the pixel at each disc's centre has the disc's colour (plain: sand,
// 222 189 133 of 255), and a good part of the picture is not the white background.
TEST(Png, ShowsTheDiscsWhereTheyAre) {
  const Scene scene = test::make_scene();
  const World world = test::make_world(scene, 50);
  const auto path = std::filesystem::path(testing::TempDir()) / "qs_writers_plain.png";
  const std::array<double, 4> view = automatic_view(world);
  const int width = 400;
  write_png(path, world, ImageField::plain, width, view);
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(image);
  const int h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  ASSERT_EQ(w, width);
  auto pixel = [&](int x, int y) {
    const unsigned char* p = data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x;
    return std::array<int, 3>{p[2], p[1], p[0]};  // cairo's ARGB32 is BGRA in memory
  };
  long drawn = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      drawn += pixel(x, y) != std::array<int, 3>{255, 255, 255} ? 1 : 0;
  }
  EXPECT_GT(static_cast<double>(drawn) / (w * h), 0.2);
  const double scale = width / (view[2] - view[0]);
  for (std::size_t i = 0; i < world.model().disc_count(); ++i) {
    // Off the centre by a quarter radius across the radius line that shows rotation.
    const double r = world.model().radius[i];
    const double a = world.state().angle[i] + 1.5707963267948966;
    const int x =
        static_cast<int>((world.state().position[i].x + 0.25 * r * std::cos(a) - view[0]) * scale);
    const int y = static_cast<int>(
        h - (world.state().position[i].y + 0.25 * r * std::sin(a) - view[1]) * scale);
    const std::array<int, 3> c = pixel(x, y);
    EXPECT_NEAR(c[0], 222, 2) << "disc " << i;
    EXPECT_NEAR(c[1], 189, 2) << "disc " << i;
    EXPECT_NEAR(c[2], 133, 2) << "disc " << i;
  }
  cairo_surface_destroy(image);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace qs::io
