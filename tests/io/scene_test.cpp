// Scene parsing: defaults, overrides, the resolved scene, and one test per class of bad input.
#include <gtest/gtest.h>

#include <string>

#include "io/error.h"
#include "io/scene.h"

namespace qs::io {
namespace {

const char* const minimal = R"(
[[particles]]
kind = "lattice"
count = 4
columns = 2
origin = [0.5, 0.5]
spacing = 1.2

[stop]
steps = 100
)";

// The error message for `text` (with overrides), or "" when it parses.
std::string error_of(const std::string& text, std::vector<std::string> sets = {}) {
  std::vector<Override> overrides;
  for (auto& s : sets)
    overrides.push_back({s});
  try {
    parse_scene(text, "scene.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, MinimalSceneGetsDocumentedDefaults) {
  const Scene s = parse_scene(minimal, "dir/scene.toml");
  EXPECT_EQ(s.name, "scene");
  EXPECT_EQ(s.world.solver.dt, 1e-3);
  EXPECT_EQ(s.world.material.friction, 0.3);
  EXPECT_EQ(s.world.gravity.y, -1.0);
  ASSERT_EQ(s.particles.size(), 1u);
  EXPECT_EQ(s.particles[0].radius.min, 0.5);
  EXPECT_EQ(s.particles[0].density, 1.0);
  EXPECT_EQ(s.stop.steps, 100u);
  EXPECT_FALSE(s.stop.settled);
  // Default intervals: 1000 series rows, 50 frames, 10 images, 10 checkpoints per run.
  EXPECT_EQ(s.output.series_every, 1u);
  EXPECT_EQ(s.output.frame_every, 2u);
  EXPECT_EQ(s.output.image_every, 10u);
  EXPECT_EQ(s.output.checkpoint_every, 10u);
  EXPECT_EQ(s.output.directory, "out/scene");
}

TEST(Scene, StopTimeBecomesStepsAndIntervalsRound) {
  const std::string text = std::string(minimal) + R"(
[solver]
dt = 0.01
[output]
frame_interval = 0.25
image_interval = 0
)";
  const Scene s = parse_scene(text, "scene.toml",
                              std::vector<Override>{{"stop.time=2.5"}, {"stop.steps=1000"}});
  EXPECT_EQ(s.stop.steps, 250u);  // the earlier of time and steps
  EXPECT_EQ(s.output.frame_every, 25u);
  EXPECT_EQ(s.output.image_every, 0u);  // 0 turns it off
}

TEST(Scene, OverridesSetNumbersStringsArraysAndNewKeys) {
  const Scene s = parse_scene(minimal, "scene.toml",
                              std::vector<Override>{{"solver.dt=0.005"},
                                                    {"material.cohesion=bonded"},
                                                    {"world.gravity=[0, -9.81]"},
                                                    {"particles.0.count=10"},
                                                    {"scene.name=my run"}});
  EXPECT_EQ(s.world.solver.dt, 0.005);
  EXPECT_EQ(s.world.cohesion, CohesionMode::bonded);
  EXPECT_EQ(s.world.gravity.y, -9.81);
  EXPECT_EQ(s.particles[0].count, 10);
  EXPECT_EQ(s.name, "my run");
}

TEST(Scene, SolverKernelKeys) {
  const Scene d = parse_scene(minimal, "scene.toml");
  EXPECT_EQ(d.world.solver.kernel, SolverKernel::automatic);
  EXPECT_EQ(d.world.solver.anderson, 0);
  EXPECT_EQ(d.world.solver.threads, 1);
  const Scene s =
      parse_scene(minimal, "scene.toml",
                  std::vector<Override>{
                      {"solver.kernel=colored"}, {"solver.anderson=3"}, {"solver.threads=2"}});
  EXPECT_EQ(s.world.solver.kernel, SolverKernel::colored);
  EXPECT_EQ(s.world.solver.anderson, 3);
  EXPECT_EQ(s.world.solver.threads, 2);
  const Scene r =
      parse_scene(minimal, "scene.toml", std::vector<Override>{{"solver.kernel=reference"}});
  EXPECT_EQ(r.world.solver.kernel, SolverKernel::reference);
  const Scene m =
      parse_scene(minimal, "scene.toml",
                  std::vector<Override>{{"solver.kernel=domains"}, {"solver.domains=4"}});
  EXPECT_EQ(m.world.solver.kernel, SolverKernel::domains);
  EXPECT_EQ(m.world.solver.domains, 4);
  const Scene f = parse_scene(minimal, "scene.toml", std::vector<Override>{{"solver.kernel=fast"}});
  EXPECT_EQ(f.world.solver.kernel, SolverKernel::fast);
  const Scene a = parse_scene(minimal, "scene.toml", std::vector<Override>{{"solver.kernel=auto"}});
  EXPECT_EQ(a.world.solver.kernel, SolverKernel::automatic);
}

TEST(Scene, ResolvedSceneParsesBackToTheSameScene) {
  const std::string text = std::string(minimal) + R"(
[[bodies]]
name = "probe"
position = [5, 5]
force = [0, -2]
[[walls]]
kind = "segment"
point = [0, 0]
end = [4, 0]
)";
  const Scene a = parse_scene(text, "scene.toml");
  const Scene b = parse_scene(a.resolved_toml, "scene.toml");
  EXPECT_EQ(a.resolved_toml, b.resolved_toml);
  EXPECT_EQ(b.bodies.at(0).force.y, -2.0);
  EXPECT_EQ(b.particles.at(0).seed, a.particles.at(0).seed);
  EXPECT_EQ(b.output.frame_every, a.output.frame_every);
  EXPECT_NE(a.resolved_json.find("\"probe\""), std::string::npos);
}

TEST(SceneErrors, UnknownKeySuggestsTheClosestKnownKey) {
  const std::string e = error_of(std::string(minimal) + "[solver]\ndtt = 0.1\n");
  EXPECT_EQ(e, "scene.toml:12:1: unknown key 'solver.dtt' (did you mean 'dt'?)");
  const std::string top = error_of(std::string(minimal) + "[materail]\nfriction = 1\n");
  EXPECT_NE(top.find("unknown key 'materail' (did you mean 'material'?)"), std::string::npos);
  const std::string far = error_of(std::string(minimal) + "[solver]\nbanana = 1\n");
  EXPECT_NE(far.find("expected one of: dt, tolerance"), std::string::npos) << far;
}

TEST(SceneErrors, WrongTypeNamesKeyPlaceAndExpectation) {
  EXPECT_EQ(error_of(std::string(minimal) + "[solver]\ndt = \"fast\"\n"),
            "scene.toml:12:6: solver.dt: expected a finite number > 0, got a string 'fast'");
  EXPECT_EQ(error_of(minimal, {"particles.0.count=2.5"}),
            "--set particles.0.count=2.5: particles[0].count: expected an integer in [1, "
            "10000000], got 2.5");
  EXPECT_NE(error_of(minimal, {"world.gravity=1"}).find("expected an array of 2 finite numbers"),
            std::string::npos);
}

TEST(SceneErrors, MissingRequiredKeys) {
  EXPECT_EQ(error_of("[[particles]]\nkind = \"lattice\"\n[stop]\nsteps = 1\n"),
            "scene.toml:1:1 [particles[0]]: missing required key 'particles[0].count'");
  EXPECT_EQ(error_of("[[particles]]\nkind = \"file\"\n[stop]\nsteps = 1\n"),
            "scene.toml:1:1 [particles[0]]: missing required key 'particles[0].path' (a file "
            "of 'x y r' lines)");
  EXPECT_NE(error_of("[[particles]]\ncount = 1\n").find("missing required key 'particles[0].kind'"),
            std::string::npos);
  EXPECT_EQ(error_of("[[particles]]\nkind='file'\npath='a.txt'\n"),
            "scene.toml: missing required table [stop] (expected stop.time or stop.steps)");
  EXPECT_NE(error_of("[stop]\nsteps = 3\n").find("the scene has no discs"), std::string::npos);
  EXPECT_NE(error_of(std::string(minimal), {"stop.steps=x"}).find("stop.steps"), std::string::npos);
}

TEST(SceneErrors, OutOfRangeValues) {
  EXPECT_EQ(error_of(minimal, {"solver.dt=0"}),
            "--set solver.dt=0: solver.dt: expected a finite number > 0, got 0");
  EXPECT_EQ(error_of(minimal, {"material.friction=-0.1"}),
            "--set material.friction=-0.1: material.friction: expected a finite number >= 0, "
            "got -0.1");
  EXPECT_EQ(error_of(minimal, {"particles.0.radius=-0.5"}),
            "--set particles.0.radius=-0.5: particles[0].radius: expected a finite number > 0, "
            "got -0.5");
  EXPECT_EQ(error_of(minimal, {"material.rolling_length=-0.25"}),
            "--set material.rolling_length=-0.25: material.rolling_length: expected a finite "
            "number >= 0, got -0.25");
  const std::vector<Override> length = {{"material.rolling_length=0.25"}};
  EXPECT_EQ(parse_scene(minimal, "s.toml", length).world.material.rolling_length, 0.25);
  EXPECT_NE(error_of(minimal, {"solver.dt=nan"}).find("got nan"), std::string::npos);
  EXPECT_NE(error_of(minimal, {"solver.max_sweeps=5"}).find("max_sweeps >= min_sweeps"),
            std::string::npos);
  EXPECT_NE(error_of(minimal, {"particles.0.radius={min=0.5, max=0.4}"}).find("expected max >="),
            std::string::npos);
}

TEST(SceneErrors, AndersonNeedsTheColouredKernel) {
  EXPECT_EQ(error_of(minimal, {"solver.anderson=3"}),
            "--set solver.anderson=3: solver.anderson: expected 0 unless kernel = \"colored\", "
            "got 3");
  EXPECT_NE(error_of(minimal, {"solver.kernel=colored", "solver.anderson=9"}).find("got 9"),
            std::string::npos);
  EXPECT_NE(error_of(minimal, {"solver.threads=0"}).find("solver.threads"), std::string::npos);
  EXPECT_EQ(error_of(minimal, {"solver.kernel=colored", "solver.anderson=3"}), "");
}

TEST(SceneErrors, ChoiceSuggestsTheClosestOption) {
  EXPECT_EQ(error_of(minimal, {"material.cohesion=bondedd"}),
            "--set material.cohesion=bondedd: material.cohesion: expected one of "
            "'all_in_range', 'bonded', got 'bondedd' (did you mean 'bonded'?)");
}

TEST(SceneErrors, TomlSyntaxErrorsGiveLineAndColumn) {
  const std::string e = error_of("[solver]\ndt = = 3\n");
  EXPECT_EQ(e.rfind("scene.toml:2:", 0), 0u) << e;
  EXPECT_NE(e.find("invalid TOML"), std::string::npos);
}

// Found by the fuzzer: toml++ 3.3.0 has undefined behaviour on some non-ASCII characters where
// only ASCII is valid, so the parser rejects them first; strings and comments keep them.
TEST(SceneErrors, NonAsciiOutsideStringsIsRejectedBeforeToml) {
  EXPECT_EQ(error_of("# T]\n\n[Owatle2d_jitt\xd2\x8d \n"),
            "scene.toml:3:15: invalid TOML: a non-ASCII character outside a string or comment");
  const Scene s =
      parse_scene(std::string(minimal) + "[scene]\nname = \"Sandk\xc3\xb6rner\" # \xc3\xb6\n",
                  "scene.toml", std::vector<Override>{{"scene.units=\xc2\xb5m"}});
  EXPECT_EQ(s.name, "Sandk\xc3\xb6rner");
  EXPECT_EQ(s.units, "\xc2\xb5m");
}

// The same toml++ fault after a multi-line string's line-ending backslash (found by
// tests/fuzz/spec_fuzz.cpp: `\` then U+032A): a backslash before a non-ASCII character, after any
// whitespace in a multi-line string, is rejected first; escapes and non-ASCII text around them
// stay.
TEST(SceneErrors, BackslashBeforeNonAsciiIsRejectedBeforeToml) {
  const std::string expected =
      "invalid TOML: a backslash before a non-ASCII character in a string (an escape is one of "
      "\\b \\t \\n \\f \\r \\\" \\\\ \\u \\U)";
  EXPECT_EQ(error_of("[scene]\nname = \"\"\" # _\\\xcc\xaa\"\"\"\n"),
            "scene.toml:2:15: " + expected);
  EXPECT_EQ(error_of("[scene]\nname = \"\"\"x\\  \n  \xce\xbc\"\"\"\n"),
            "scene.toml:2:12: " + expected);
  EXPECT_EQ(error_of("[scene]\nname = \"x\\\xce\xbc\"\n"), "scene.toml:2:10: " + expected);
  const Scene s = parse_scene(
      std::string(minimal) + "[scene]\nname = \"\"\"Sand\\\n  k\xc3\xb6rner \\u00b5\"\"\"\n",
      "scene.toml");
  EXPECT_EQ(s.name, "Sandk\xc3\xb6rner \xc2\xb5");
}

// ... and in a bare token that a quote does not end (found by tests/fuzz/scene_fuzz.cpp: `15"`
// then U+00F9): a quote starts a string only where a key or a value may start.
TEST(SceneErrors, QuoteInsideABareTokenDoesNotStartAString) {
  EXPECT_EQ(error_of("[solver]\ndt = 15\"==\xc3\xb9\"\n"),
            "scene.toml:2:11: invalid TOML: a non-ASCII character outside a string or comment");
  const Scene s = parse_scene(
      std::string(minimal) + "[scene]\nname = '\xc3\xb9'\nunits = \"\xc3\xb9\" # \"\xc3\xb9\n",
      "scene.toml");
  EXPECT_EQ(s.name, "\xc3\xb9");
  EXPECT_EQ(s.units, "\xc3\xb9");
}

TEST(SceneErrors, BadOverrides) {
  EXPECT_EQ(error_of(minimal, {"solver.dt"}), "--set solver.dt: expected key.path=value");
  EXPECT_NE(error_of(minimal, {"particles.3.count=1"}).find("is not an index in [0, 1)"),
            std::string::npos);
  EXPECT_NE(error_of(minimal, {"solver..dt=1"}).find("empty key"), std::string::npos);
  EXPECT_NE(error_of(minimal, {"stop.steps.x=1"}).find("not a table"), std::string::npos);
}

TEST(SceneErrors, BodiesNeedUniqueNames) {
  const std::string two = std::string(minimal) +
                          "[[bodies]]\nname='a'\nposition=[9,9]\n"
                          "[[bodies]]\nname='a'\nposition=[12,9]\n";
  EXPECT_NE(error_of(two).find("a body named 'a' already exists"), std::string::npos);
  EXPECT_NE(error_of(std::string(minimal) + "[[bodies]]\nname='a b'\nposition=[9,9]\n")
                .find("expected a name of letters"),
            std::string::npos);
}

TEST(SceneErrors, EveryMessageIsOneLine) {
  for (const std::string& e :
       {error_of("x = [\n"), error_of("\"\\u0000\" = 1\n"), error_of(minimal, {"a.b=\n"})}) {
    EXPECT_FALSE(e.empty());
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace qs::io
