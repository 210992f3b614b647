// libFuzzer target: the run folder that `quicksand view` reads (io/viewer.h). After the first
// byte, the bytes are cut at NUL bytes into series.pvd, a particles frame, a contacts frame,
// series.csv and manifest.json, written into a folder of this process. When the first byte is
// even, series.pvd is replaced by a fixed one that lists the two frames, so that the fuzzer
// reaches the frame reader. Either the folder reads, and the page is made, or an InputError
// names the file, never a crash or a hang.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "io/error.h"
#include "io/viewer.h"

namespace {

namespace fs = std::filesystem;

void write(const fs::path& file, std::string_view bytes) {
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<long>(bytes.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path folder =
      fs::temp_directory_path() / ("qs_viewer_fuzz_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder / "frames");
  const std::string_view bytes =
      size > 0 ? std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1) : "";
  std::vector<std::string_view> parts;
  for (std::size_t at = 0; parts.size() < 5;) {
    const std::size_t nul = bytes.find('\0', at);
    parts.push_back(bytes.substr(at, nul == std::string_view::npos ? bytes.size() - at : nul - at));
    if (nul == std::string_view::npos) break;
    at = nul + 1;
  }
  parts.resize(5);
  const bool own_pvd = size > 0 && (data[0] & 1u) != 0;
  write(folder / "series.pvd",
        own_pvd ? parts[0]
                : "<DataSet timestep=\"0\" part=\"0\" file=\"frames/p.vtp\"/>\n"
                  "<DataSet timestep=\"0\" part=\"1\" file=\"frames/c.vtp\"/>\n");
  write(folder / "frames" / "p.vtp", parts[1]);
  write(folder / "frames" / "c.vtp", parts[2]);
  write(folder / "series.csv", parts[3]);
  write(folder / "manifest.json", parts[4]);
  try {
    const qs::io::ViewerRun run = qs::io::read_viewer_run(folder);
    if (run.frames.empty()) __builtin_trap();
    (void)qs::io::viewer_html(run);
  } catch (const qs::io::InputError&) {
  }
  return 0;
}
