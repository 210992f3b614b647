#include "run_progress.h"

#include <concepts>
#include <type_traits>

#include "io/binary.h"

namespace quicksand {
namespace {

// Every field in the format's order, each once; the encoder and the decoder follow it.
static_assert(sizeof(RunProgress) == 152, "RunProgress changed: list the new field here");
template <class P, class F>
requires std::same_as<std::remove_const_t<P>, RunProgress>
void for_each_field(P& p, F&& f) {
  f(p.settled_steps);
  f(p.series_bytes);
  f(p.frames);
  f(p.images);
  f(p.sweeps_total);
  f(p.capped_steps);
  f(p.sweeps_max);
  f(p.max_overlap);
  f(p.bonds_formed);
  f(p.bonds_broken);
  f(p.wall_seconds);
  f(p.view);
}

// Added after the first record's fields; a record that ends before them is an earlier one.
template <class P, class F>
requires std::same_as<std::remove_const_t<P>, RunProgress>
void for_each_later_field(P& p, F&& f) {
  f(p.last_contacts);
  f(p.last_max_overlap);
}

struct Writer {
  qs::io::Encoder& e;
  void operator()(std::uint64_t v) { e.u64(v); }
  void operator()(std::int64_t v) { e.i64(v); }
  void operator()(double v) { e.f64(v); }
  void operator()(const std::vector<qs::io::FrameRecord>& frames) {
    e.u64(frames.size());
    for (const qs::io::FrameRecord& f : frames) {
      e.u64(f.step);
      e.f64(f.time);
    }
  }
  void operator()(const std::array<double, 4>& view) {
    for (const double v : view)
      e.f64(v);
  }
};

struct Reader {
  qs::io::Decoder& in;
  void operator()(std::uint64_t& v) { v = in.u64(); }
  void operator()(std::int64_t& v) { v = in.i64(); }
  void operator()(double& v) { v = in.f64(); }
  void operator()(std::vector<qs::io::FrameRecord>& frames) {
    const std::uint64_t n = in.count(16);
    frames.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::uint64_t step = in.u64();
      frames.push_back({step, in.f64()});
    }
  }
  void operator()(std::array<double, 4>& view) {
    for (double& v : view)
      v = in.f64();
  }
};

}  // namespace

std::string encode_run_progress(const RunProgress& progress) {
  qs::io::Encoder e;
  for_each_field(progress, Writer{e});
  for_each_later_field(progress, Writer{e});
  return std::move(e.out);
}

RunProgress decode_run_progress(std::string_view bytes, const std::string& name) {
  qs::io::Decoder in(bytes, name);
  RunProgress progress;
  for_each_field(progress, Reader{in});
  if (!in.done()) for_each_later_field(progress, Reader{in});
  if (!in.done()) in.fail("unexpected bytes after the data");
  return progress;
}

}  // namespace quicksand
