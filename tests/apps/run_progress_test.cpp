// The run's output progress as the command keeps it in a checkpoint: read from a version 1 file,
// a bit-exact round trip, and damaged records rejected.
#include "run_progress.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "io/checkpoint.h"
#include "io/error.h"

namespace quicksand {
namespace {

// The progress tests/io/data/checkpoint_v1.qsc was written with.
RunProgress version_1_progress() {
  RunProgress p;
  p.settled_steps = 3;
  p.series_bytes = 1234;
  p.frames = {{0, 0.0}, {10, 0.1}};
  p.images = 2;
  p.sweeps_total = 4567;
  p.capped_steps = 1;
  p.sweeps_max = 89;
  p.max_overlap = 0.001;
  p.bonds_formed = 5;
  p.bonds_broken = 2;
  p.wall_seconds = 1.5;
  p.view = {-1, -1, 11, 13};
  return p;
}

TEST(RunProgress, ReadFromAVersion1Checkpoint) {
  const qs::io::Checkpoint c = qs::io::read_checkpoint(std::filesystem::path(QS_SOURCE_DIR) /
                                                       "tests/io/data/checkpoint_v1.qsc");
  EXPECT_TRUE(decode_run_progress(c.run_data, "v1.qsc") == version_1_progress());
  // The fields added since (the last step's contacts and overlap, 8 bytes each) follow the first
  // record's bytes unchanged.
  const std::string now = encode_run_progress(version_1_progress());
  EXPECT_EQ(now.size(), c.run_data.size() + 16);
  EXPECT_EQ(now.substr(0, c.run_data.size()), c.run_data);
}

TEST(RunProgress, RoundTripAndDamage) {
  RunProgress p = version_1_progress();
  p.last_contacts = 21;
  p.last_max_overlap = 3e-7;
  const std::string bytes = encode_run_progress(p);
  EXPECT_TRUE(decode_run_progress(bytes, "x") == p);
  auto error = [](const std::string& b) {
    try {
      decode_run_progress(b, "run/checkpoint.qsc");
    } catch (const qs::io::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error(bytes.substr(0, bytes.size() - 1)),
            "run/checkpoint.qsc: not a valid checkpoint: truncated");
  EXPECT_EQ(error(bytes + "x"),
            "run/checkpoint.qsc: not a valid checkpoint: unexpected bytes after the data");
  EXPECT_EQ(error(""), "run/checkpoint.qsc: not a valid checkpoint: truncated");
}

}  // namespace
}  // namespace quicksand
