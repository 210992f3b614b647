#include "io/sample_folder.h"

#include <cmath>
#include <limits>

#include "io/error.h"
#include "io/scene.h"
#include "text/json.h"
#include "text/numbers.h"

namespace qs::io {
namespace {

using text::Json;

// A number the summary must hold, of the kind and range a preparation writes.
class SummaryReader {
 public:
  SummaryReader(const Json& root, std::string source) : root_(root), source_(std::move(source)) {}

  double number(const char* key, double lo, double hi) const {
    const Json& v = find(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo ||
        v.get<double>() > hi) {
      fail(key, "expected a finite number in [" + text::format_number(lo) + ", " +
                    text::format_number(hi) + "]");
    }
    return v.get<double>();
  }
  std::int64_t integer(const char* key, std::int64_t lo) const {
    const Json& v = find(key);
    if (!v.is_number_integer() ||
        (v.is_number_unsigned() &&
         v.get<std::uint64_t>() > std::numeric_limits<std::int64_t>::max()) ||
        v.get<std::int64_t>() < lo) {
      fail(key, "expected an integer >= " + std::to_string(lo));
    }
    return v.get<std::int64_t>();
  }
  [[noreturn]] void fail(const char* key, const std::string& what) const {
    throw InputError(source_ + ": '" + key + "': " + what);
  }

 private:
  const Json& find(const char* key) const {
    const auto it = root_.find(key);
    if (it == root_.end()) fail(key, "missing (expected the summary of a prepared sample)");
    return *it;
  }
  const Json& root_;
  std::string source_;
};

}  // namespace

SampleFolder parse_sample_folder(std::string_view checkpoint_bytes, std::string_view summary_text,
                                 const std::filesystem::path& folder) {
  const std::string qsc = (folder / "sample.qsc").string();
  const std::string summary = (folder / "summary.json").string();
  SampleFolder s;
  s.checkpoint = decode_checkpoint(checkpoint_bytes, qsc);
  Json root;
  try {
    root = text::parse_json(summary_text, summary);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  if (!root.is_object()) throw InputError(summary + ": expected a JSON object");
  const SummaryReader r(root, summary);
  s.seed = static_cast<std::uint64_t>(r.integer("seed", 0));
  s.particles = r.integer("particles", 1);
  s.volume_fraction = r.number("volume_fraction", 0.0, 1.0);
  s.cohesive_force = r.number("cohesive_force", 0.0, std::numeric_limits<double>::max());
  const std::size_t discs = s.checkpoint.model.radius.size();
  if (static_cast<std::uint64_t>(s.particles) != discs) {
    r.fail("particles", "expected " + std::to_string(discs) + ", the discs of " + qsc +
                            " (the two files are not of one sample)");
  }
  if (s.cohesive_force != s.checkpoint.model.def.material.cohesion_force) {
    r.fail("cohesive_force",
           "expected " + text::format_number(s.checkpoint.model.def.material.cohesion_force) +
               ", the cohesion force of " + qsc + " (the two files are not of one sample)");
  }
  return s;
}

SampleFolder read_sample_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError(folder.string() + ": not a folder (expected a prepared sample's folder)");
  }
  return parse_sample_folder(read_text_file(folder / "sample.qsc"),
                             read_text_file(folder / "summary.json"), folder);
}

}  // namespace qs::io
