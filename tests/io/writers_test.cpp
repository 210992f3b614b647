// Writers: VTP/PVD are well-formed XML with the right counts, CSV rows match the header, PNG is
// a PNG of the requested size.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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

}  // namespace
}  // namespace qs::io
