// Particle generation, particle files and the initial-overlap check.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/error.h"
#include "io/particles.h"
#include "io/scene.h"

namespace qs::io {
namespace {

Scene scene_of(const std::string& particles, const std::string& extra = "") {
  return parse_scene(particles + "\n[stop]\nsteps = 10\n" + extra, "scene.toml");
}

std::string error_of(const Scene& scene) {
  try {
    build_world(scene, make_discs(scene));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Particles, LatticeFillsRowsFromTheOrigin) {
  const Scene s = scene_of(
      "[[particles]]\nkind='lattice'\ncount=5\ncolumns=2\norigin=[1,2]\nspacing=1.5\nradius=0.5");
  const DiscList d = make_discs(s);
  ASSERT_EQ(d.discs.size(), 5u);
  EXPECT_EQ(d.discs[1].position.x, 2.5);
  EXPECT_EQ(d.discs[1].position.y, 2.0);
  EXPECT_EQ(d.discs[4].position.x, 1.0);
  EXPECT_EQ(d.discs[4].position.y, 5.0);
  EXPECT_EQ(d.discs[3].radius, 0.5);
}

TEST(Particles, BoxFillIsDeterministicInsideTheBoxAndFreeOfOverlaps) {
  const std::string block =
      "[[particles]]\nkind='box_fill'\ncount=150\nbox=[0,0,20,20]\nseed=3\n"
      "radius={min=0.3, max=0.6}";
  const DiscList a = make_discs(scene_of(block));
  const DiscList b = make_discs(scene_of(block));
  ASSERT_EQ(a.discs.size(), 150u);
  for (std::size_t i = 0; i < a.discs.size(); ++i) {
    const DiscDef& d = a.discs[i];
    EXPECT_EQ(d.position, b.discs[i].position);
    EXPECT_GE(d.radius, 0.3);
    EXPECT_LT(d.radius, 0.6);
    EXPECT_GE(d.position.x - d.radius, 0.0);
    EXPECT_LE(d.position.y + d.radius, 20.0);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(length(d.position - a.discs[j].position), d.radius + a.discs[j].radius);
    }
  }
  const DiscList c = make_discs(parse_scene(block + "\n[stop]\nsteps=1\n", "s.toml",
                                            std::vector<Override>{{"particles.0.seed=4"}}));
  EXPECT_NE(c.discs[0].position, a.discs[0].position);
}

// A 5 x 5 box takes discs of radius 0.5 (0.785 each) up to the jamming coverage of random
// addition, 0.547: 17.4 discs. 18 are refused before any is placed; 17 are tried, and with 50
// attempts a disc the filling itself gives up.
TEST(Particles, BoxFillThatCannotFitSaysSo) {
  const auto fill = [](int count) {
    return scene_of("[[particles]]\nkind='box_fill'\ncount=" + std::to_string(count) +
                    "\nbox=[0,0,5,5]\nmax_attempts=50");
  };
  const std::string refused = error_of(fill(18));
  EXPECT_NE(refused.find("box_fill cannot fit 18 discs: at radius 0.5 they would cover 0.565 of "
                         "the box, beyond the 0.547 at which random addition jams"),
            std::string::npos)
      << refused;
  const std::string tried = error_of(fill(17));
  EXPECT_NE(tried.find("box_fill placed only"), std::string::npos) << tried;
  EXPECT_EQ(error_of(fill(500)).find("box_fill placed only"), std::string::npos);
}

// A scene whose discs would need more memory than the machine has is refused before any disc is
// made, with the estimate: 200 blocks of 10^7 discs, 2 * 10^9 discs of 2 KiB, 3.7 TiB.
TEST(Particles, AScenePastTheMachinesMemoryIsRefusedUpFront) {
  std::string blocks;
  for (int k = 0; k < 200; ++k) {
    blocks += "[[particles]]\nkind='lattice'\ncount=10000000\ncolumns=1000\norigin=[0," +
              std::to_string(20000 * k) + "]\nspacing=2\nradius=0.5\n";
  }
  const std::string error = error_of(scene_of(blocks));
  EXPECT_NE(error.find("scene.toml: 2000000000 discs need about 3.7 TiB of memory (estimate: "
                       "2.0 KiB a disc), more than this machine's"),
            std::string::npos)
      << error;
}

TEST(ParticleFile, ReadsXYRWithCommentsAndBlankLines) {
  std::vector<std::string> origin;
  const auto discs =
      parse_particle_text("# x y r\n1 2 0.5\n\n3.5\t4 0.25  # last\n", "p.txt", &origin);
  ASSERT_EQ(discs.size(), 2u);
  EXPECT_EQ(discs[1].position.x, 3.5);
  EXPECT_EQ(discs[1].radius, 0.25);
  EXPECT_EQ(origin[1], "p.txt:4");
}

std::string file_error(const std::string& text) {
  try {
    parse_particle_text(text, "p.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParticleFile, MalformedLinesNameLineAndColumn) {
  EXPECT_EQ(file_error("1 2 0.5\n1 abc 0.5\n"),
            "p.txt:2:3: expected a finite number (y), got 'abc'");
  EXPECT_EQ(file_error("1 2\n"), "p.txt:1: expected 3 values 'x y r' per line, got 2");
  EXPECT_EQ(file_error("1 2 3 4\n"), "p.txt:1:7: expected 3 values 'x y r' per line, found more");
  EXPECT_EQ(file_error("1 2 -0.5\n"), "p.txt:1:5: expected a radius > 0, got -0.5");
  EXPECT_EQ(file_error("1 2 inf\n"), "p.txt:1:5: expected a finite number (r), got 'inf'");
  EXPECT_EQ(file_error("# nothing\n"), "p.txt: no discs found (expected lines 'x y r')");
}

TEST(ParticleFile, UnreadableFileNamesTheSceneKeyAndTheReason) {
  const Scene s = scene_of("[[particles]]\nkind='file'\npath='no/such/file.txt'");
  const std::string e = error_of(s);
  EXPECT_NE(e.find("particles[0].path"), std::string::npos) << e;
  EXPECT_NE(e.find("No such file or directory"), std::string::npos) << e;
}

TEST(ParticleFile, ImportsTheBenchmarkSceneFile) {
  const std::filesystem::path bench =
      std::filesystem::path(QS_SOURCE_DIR) / "examples/data/settle2d_jitter_1000.txt";
  const Scene s = scene_of("[[particles]]\nkind='file'\npath='" + bench.string() + "'",
                           "[[walls]]\nkind='half_plane'\npoint=[0,0]\nnormal=[0,1]\n");
  const World w = build_world(s, make_discs(s));
  EXPECT_EQ(w.model().disc_count(), 1000u);
}

TEST(InitialOverlap, BeyondTheToleranceIsAnErrorNamingBothDiscs) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "qs_overlap";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "p.txt") << "0 1 0.5\n0.9 1 0.5\n";
  const std::string scene = "[[particles]]\nkind='file'\npath='p.txt'\n[stop]\nsteps=1\n";
  const Scene s = parse_scene(scene, dir / "scene.toml");
  const std::string e = error_of(s);
  EXPECT_NE(e.find("p.txt:1: initial overlap of 0.1 with "), std::string::npos) << e;
  EXPECT_NE(e.find("p.txt:2 (expected at most"), std::string::npos) << e;
  // Within a raised tolerance it is accepted.
  const Scene relaxed = parse_scene(scene, dir / "scene.toml",
                                    std::vector<Override>{{"world.max_initial_overlap=0.2"}});
  EXPECT_EQ(error_of(relaxed), "");
  // A disc in a wall.
  const Scene wall = parse_scene(
      "[[bodies]]\nname='b'\nposition=[0,0.2]\n[[walls]]\nkind='half_plane'\npoint=[0,0]\n"
      "normal=[0,1]\n[stop]\nsteps=1\n",
      "scene.toml");
  EXPECT_NE(error_of(wall).find("body 'b': initial overlap of 0.3 with walls[0]"),
            std::string::npos);
}

}  // namespace
}  // namespace qs::io
