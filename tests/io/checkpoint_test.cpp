// Checkpoints: a bit-exact round trip, identical continuation, and rejection of damaged files.
#include <gtest/gtest.h>

#include "io/checkpoint.h"
#include "io/error.h"
#include "world_fixture.h"

namespace qs::io {
namespace {

Checkpoint sample_checkpoint(const World& world) {
  Checkpoint c = capture_world(world);
  c.scene_file = "pile.toml";
  c.scene_text = test::pile_scene;
  c.overrides = {"solver.dt=0.01"};
  c.body_index = {40};
  c.progress.frames = {{0, 0.0}, {10, 0.1}};
  c.progress.series_bytes = 1234;
  c.progress.view = {-1, -1, 11, 13};
  return c;
}

TEST(Checkpoint, RoundTripIsBitExact) {
  const Scene scene = test::make_scene();
  const World world = test::make_world(scene, 120);
  ASSERT_GT(world.state().contacts.size(), 0u);
  const Checkpoint c = sample_checkpoint(world);
  const Checkpoint back = decode_checkpoint(encode_checkpoint(c), "test");
  EXPECT_TRUE(back.state == world.state());
  EXPECT_EQ(hash_state(back.state), hash_state(world.state()));
  EXPECT_TRUE(back.progress == c.progress);
  EXPECT_EQ(back.scene_text, c.scene_text);
  EXPECT_EQ(back.overrides, c.overrides);
  EXPECT_EQ(back.body_index, c.body_index);
  EXPECT_TRUE(same_settings(back.def, world.model().def));
  EXPECT_EQ(encode_checkpoint(back), encode_checkpoint(c));
}

TEST(Checkpoint, RestoredWorldContinuesIdentically) {
  const Scene scene = test::make_scene();
  World world = test::make_world(scene, 120);
  World restored = restore_world(decode_checkpoint(encode_checkpoint(capture_world(world)), "t"));
  const Model& a = world.model();
  const Model& b = restored.model();
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.gravity_scale, b.gravity_scale);
  EXPECT_EQ(a.walls.size(), b.walls.size());
  for (int s = 0; s < 80; ++s) {
    world.step();
    restored.step();
  }
  EXPECT_EQ(hash_state(world.state()), hash_state(restored.state()));
}

// tests/io/data/checkpoint_v1.qsc: the pile fixture after 60 steps, written by format version 1
// with these inputs and progress.
TEST(Checkpoint, ReadsFormatVersion1) {
  const Checkpoint c =
      read_checkpoint(std::filesystem::path(QS_SOURCE_DIR) / "tests/io/data/checkpoint_v1.qsc");
  EXPECT_EQ(hash_state(c.state), 0xb3da8fcb31ef9caaULL);
  EXPECT_EQ(c.state.step, 60u);
  EXPECT_EQ(c.scene_file, "pile.toml");
  EXPECT_EQ(c.scene_text, test::pile_scene);
  EXPECT_EQ(c.overrides, std::vector<std::string>{"solver.dt=0.01"});
  EXPECT_EQ(c.body_index, std::vector<int>{40});
  EXPECT_EQ(c.progress.series_bytes, 1234u);
  EXPECT_EQ(c.progress.sweeps_total, 4567u);
  EXPECT_EQ(c.progress.frames.size(), 2u);
  EXPECT_EQ(c.progress.view[2], 11.0);
  const Scene scene = test::make_scene();
  EXPECT_TRUE(same_settings(c.def, scene.world));
  // The restored world continues as the uninterrupted one.
  World restored = restore_world(c);
  for (int s = 0; s < 40; ++s)
    restored.step();
  EXPECT_EQ(hash_state(restored.state()), hash_state(test::make_world(scene, 100).state()));
}

std::string decode_error(const std::string& bytes) {
  try {
    decode_checkpoint(bytes, "run/checkpoint.qsc");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, DamagedFilesAreRejected) {
  const Scene scene = test::make_scene();
  const std::string good = encode_checkpoint(sample_checkpoint(test::make_world(scene, 30)));
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x10);
  EXPECT_EQ(decode_error(flipped),
            "run/checkpoint.qsc: not a valid checkpoint: checksum mismatch (the file is corrupt)");
  EXPECT_EQ(decode_error(good.substr(0, good.size() - 3)),
            "run/checkpoint.qsc: not a valid checkpoint: wrong length (truncated?)");
  EXPECT_EQ(decode_error("hello"),
            "run/checkpoint.qsc: not a valid checkpoint: missing the QSCHECK header");
  std::string future = good;
  future[8] = 9;
  EXPECT_EQ(decode_error(future),
            "run/checkpoint.qsc: checkpoint format version 9, this quicksand reads version 1");
}

// The format writes these types field by field; when one grows, extend checkpoint.cpp (and bump
// checkpoint_version), then update the size here.
TEST(Checkpoint, EngineTypesHaveTheFieldsTheFormatKnows) {
  EXPECT_EQ(sizeof(ContactMemory), 48u) << "ContactMemory changed: update src/io/checkpoint.cpp";
  EXPECT_EQ(sizeof(State), 200u) << "State changed: update src/io/checkpoint.cpp";
  EXPECT_EQ(sizeof(WallDef), 56u) << "WallDef changed: update src/io/checkpoint.cpp";
}

}  // namespace
}  // namespace qs::io
