// Checkpoints: a bit-exact round trip, identical continuation, and rejection of damaged files.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/binary.h"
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
  c.run_data = std::string("the command's own record\0of its outputs", 39);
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
  EXPECT_EQ(back.run_data, c.run_data);
  EXPECT_EQ(back.scene_text, c.scene_text);
  EXPECT_EQ(back.overrides, c.overrides);
  EXPECT_EQ(back.body_index, c.body_index);
  EXPECT_EQ(back.version, checkpoint_version);
  EXPECT_TRUE(same_settings(world.model().def, back));
  EXPECT_EQ(encode_checkpoint(back), encode_checkpoint(c));
}

// The file streamed from a world's own model and state is the encoded checkpoint of its copy,
// byte for byte; and a streaming encoder gives a plain one's bytes whatever its piece size.
TEST(Checkpoint, StreamedFromTheWorldEqualsTheEncodedCopy) {
  const Scene scene = test::make_scene();
  const World world = test::make_world(scene, 120);
  const Checkpoint c = sample_checkpoint(world);
  Checkpoint rest = c;
  rest.model = {};
  rest.state = {};
  const std::filesystem::path file =
      std::filesystem::path(testing::TempDir()) / "qs_checkpoint_streamed.qsc";
  write_checkpoint(file, rest, world.inputs(), world.state());
  const std::string written = read_text_file(file);
  EXPECT_EQ(written, encode_checkpoint(c));
  EXPECT_TRUE(decode_checkpoint(written, "streamed").state == world.state());
  std::filesystem::remove(file);

  // The header and the checksum around the payload alone are the encoder's.
  const std::string encoded = encode_checkpoint(c);
  EXPECT_EQ(checkpoint_file_of_payload(std::string_view(encoded).substr(24, encoded.size() - 32)),
            encoded);

  for (const std::size_t chunk : {1, 7, 64}) {
    std::string pieces;
    int calls = 0;
    Encoder streamed = Encoder::streaming(
        [&](std::string_view piece) {
          pieces.append(piece);
          ++calls;
        },
        chunk);
    Encoder plain;
    for (Encoder* e : {&streamed, &plain}) {
      e->u32(0xdeadbeef);
      e->str("a string longer than a piece");
      e->f64(-1.5);
      e->bytes("raw");
    }
    streamed.flush();
    EXPECT_EQ(pieces, plain.out) << "chunk " << chunk;
    EXPECT_GT(calls, chunk < 64 ? 4 : 0) << "chunk " << chunk;
  }
}

// Every solver setting is stored: the restored World is the captured one, kernel included.
TEST(Checkpoint, StoresEverySolverSetting) {
  const Scene scene = test::make_scene();
  World world = test::make_world(scene, 30);
  SolverSettings& s = world.mutable_def().solver;
  s.kernel = SolverKernel::colored;
  s.relaxation = 1.3;
  s.threads = 3;
  s.anderson = 4;
  s.anderson_every = 2;
  s.domains = 5;
  world.mutable_def().material.rolling_length = 0.3;
  world.mutable_def().material.bond_moment = 2.5;
  const Checkpoint back = decode_checkpoint(encode_checkpoint(sample_checkpoint(world)), "t");
  const SolverSettings& b = back.model.def.solver;
  EXPECT_EQ(b.kernel, SolverKernel::colored);
  EXPECT_EQ(b.relaxation, 1.3);
  EXPECT_EQ(b.threads, 3);
  EXPECT_EQ(b.anderson, 4);
  EXPECT_EQ(b.anderson_every, 2);
  EXPECT_EQ(b.domains, 5);
  EXPECT_EQ(back.model.def.material.rolling_length, 0.3);
  EXPECT_EQ(back.model.def.material.bond_moment, 2.5);
  EXPECT_TRUE(same_settings(world.model().def, back));
  WorldDef other = world.model().def;
  other.solver.domains = 6;
  EXPECT_FALSE(same_settings(other, back));
  World restored = restore_world(back);
  for (int k = 0; k < 20; ++k) {
    world.step();
    restored.step();
  }
  EXPECT_EQ(hash_state(world.state()), hash_state(restored.state()));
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
// (before the solver kernel and its settings were stored) with a run progress of 152 bytes.
Checkpoint read_version_1() {
  return read_checkpoint(std::filesystem::path(QS_SOURCE_DIR) / "tests/io/data/checkpoint_v1.qsc");
}

TEST(Checkpoint, ReadsFormatVersion1) {
  const Checkpoint c = read_version_1();
  EXPECT_EQ(c.version, 1u);
  EXPECT_EQ(hash_state(c.state), 0xb3da8fcb31ef9caaULL);
  EXPECT_EQ(c.state.step, 60u);
  EXPECT_EQ(c.scene_file, "pile.toml");
  EXPECT_EQ(c.scene_text, test::pile_scene);
  EXPECT_EQ(c.overrides, std::vector<std::string>{"solver.dt=0.01"});
  EXPECT_EQ(c.body_index, std::vector<int>{40});
  EXPECT_EQ(c.run_data.size(), 152u);
  const Scene scene = test::make_scene();
  EXPECT_TRUE(same_settings(scene.world, c));
  // The settings version 1 lacks take their defaults; a scene that sets them still matches.
  EXPECT_EQ(c.model.def.solver.kernel, SolverSettings{}.kernel);
  WorldDef colored = scene.world;
  colored.solver.kernel = SolverKernel::colored;
  EXPECT_TRUE(same_settings(colored, c));
  colored.solver.dt = 0.02;
  EXPECT_FALSE(same_settings(colored, c));
  // The restored world continues as the uninterrupted one.
  World restored = restore_world(c);
  for (int s = 0; s < 40; ++s)
    restored.step();
  EXPECT_EQ(hash_state(restored.state()), hash_state(test::make_world(scene, 100).state()));
  // Written again, it is a checkpoint of the current version with the same contents.
  const Checkpoint again = decode_checkpoint(encode_checkpoint(c), "again");
  EXPECT_EQ(again.version, checkpoint_version);
  EXPECT_TRUE(again.state == c.state);
  EXPECT_EQ(again.run_data, c.run_data);
  EXPECT_TRUE(same_settings(c.model.def, again));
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
  EXPECT_EQ(
      decode_error(future),
      "run/checkpoint.qsc: checkpoint format version 9, this quicksand reads versions 1 to 4");
}

// The format writes these types field by field; when one grows, add the field to its list
// (qs/fields.h for State and ContactMemory, src/io/checkpoint.cpp for the others, with a new
// checkpoint_version), then update the size here.
TEST(Checkpoint, EngineTypesHaveTheFieldsTheFormatKnows) {
  EXPECT_EQ(sizeof(ContactMemory), 48u) << "ContactMemory changed: update qs/fields.h";
  EXPECT_EQ(sizeof(State), 200u) << "State changed: update qs/fields.h";
  EXPECT_EQ(sizeof(WallDef), 56u) << "WallDef changed: update src/io/checkpoint.cpp";
  EXPECT_EQ(sizeof(Material), 48u) << "Material changed: update src/io/checkpoint.cpp";
  EXPECT_EQ(sizeof(SolverSettings), 80u) << "SolverSettings changed: update src/io/checkpoint.cpp";
  EXPECT_EQ(sizeof(WorldDef), 200u) << "WorldDef changed: update src/io/checkpoint.cpp";
  EXPECT_EQ(sizeof(ModelInputs), 320u) << "ModelInputs changed: update src/io/checkpoint.cpp";
}

}  // namespace
}  // namespace qs::io
