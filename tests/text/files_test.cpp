// The file helpers (text/files.h): an atomic write replaces the file whole and leaves no
// temporary; a read names the file and the reason when it fails.
#include "text/files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace qs::text {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("qs_text_files_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Files, AtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = scratch("write");
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", std::string("second\0with nul", 15));
  EXPECT_EQ(read_file(dir / "a.txt"), std::string("second\0with nul", 15));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir))
    ++entries;
  EXPECT_EQ(entries, 1u);
  EXPECT_THROW(write_file_atomic(dir / "no" / "such" / "folder.txt", "x"), std::runtime_error);
}

// A file made piece by piece is the pieces in order; a producer that fails leaves the old file
// and no temporary.
TEST(Files, StreamedAtomicWriteIsThePiecesOrNothing) {
  const fs::path dir = scratch("streamed");
  write_file_atomic(dir / "a.txt", "old");
  write_file_atomic(dir / "a.txt", [](const ByteSink& write) {
    write("one ");
    write("");
    write(std::string("two\0", 4));
  });
  EXPECT_EQ(read_file(dir / "a.txt"), std::string("one two\0", 8));
  EXPECT_THROW(write_file_atomic(dir / "a.txt",
                                 [](const ByteSink& write) {
                                   write("half");
                                   throw std::runtime_error("the producer fails");
                                 }),
               std::runtime_error);
  EXPECT_EQ(read_file(dir / "a.txt"), std::string("one two\0", 8));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir))
    ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST(Files, ReadNamesTheFileAndTheReason) {
  const fs::path dir = scratch("read");
  for (const fs::path& p : {dir / "missing.txt", dir}) {
    try {
      read_file(p);
      FAIL() << p << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string() + ": cannot read"), std::string::npos)
          << e.what();
    }
  }
  write_file_atomic(dir / "empty.txt", "");
  EXPECT_EQ(read_file(dir / "empty.txt"), "");
}

}  // namespace
}  // namespace qs::text
