#include "data_dir.h"

#include <array>
#include <stdexcept>

namespace quicksand {
namespace fs = std::filesystem;

namespace {

std::array<fs::path, 2> candidates() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path bin = ec ? fs::current_path() : exe.parent_path();
  return {(bin / ".." / "share" / "quicksand").lexically_normal(), bin / "share" / "quicksand"};
}

}  // namespace

fs::path data_file(const std::string& file) {
  const std::array<fs::path, 2> folders = candidates();
  std::error_code ec;
  for (const fs::path& folder : folders) {
    if (fs::exists(folder / file, ec)) return folder / file;
  }
  throw std::runtime_error("cannot find " + file + " beside the quicksand binary (looked in " +
                           folders[0].string() + " and " + folders[1].string() +
                           "; a build puts it in share/quicksand/ of the build folder, cmake "
                           "--install in share/quicksand/ of the prefix)");
}

fs::path data_folder() {
  std::error_code ec;
  for (const fs::path& folder : candidates()) {
    if (fs::is_directory(folder, ec)) return folder;
  }
  return {};
}

}  // namespace quicksand
