#include "io/checkpoint.h"

#include <concepts>
#include <cstring>
#include <iterator>
#include <type_traits>

#include "io/binary.h"
#include "io/error.h"
#include "io/scene.h"
#include "qs/fields.h"
#include "text/files.h"

namespace qs::io {
namespace {

constexpr char magic[8] = {'Q', 'S', 'C', 'H', 'E', 'C', 'K', '\n'};
constexpr std::size_t header_size = 24;  // magic, version, reserved, payload length
constexpr std::size_t trailer_size = 8;  // checksum
constexpr std::uint32_t oldest_version = 1;

constexpr std::uint64_t fnv1a_start = 0xcbf29ce484222325ULL;

// FNV-1a of `bytes`, continued from `h` (the hash of what came before them).
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = fnv1a_start) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// ---- What the payload holds, each list once ---------------------------------------------------
// The encoder, the decoder and same_settings follow these; State and ContactMemory follow
// qs/fields.h. tests/io/checkpoint_test.cpp fails when one of these types grows, so that a new
// field is added here (with the format version that adds it) rather than forgotten.

// Every WorldDef field, in the format's order, with the version that added it; f(name, field).
template <class D, class F>
requires std::same_as<std::remove_const_t<D>, WorldDef>
void for_each_setting(D& d, std::uint32_t version, F&& f) {
  auto field = [&](const char* name, auto& value, std::uint32_t since) {
    if (since <= version) f(name, value);
  };
  field("gravity", d.gravity, 1);
  field("fluid density", d.fluid_density, 1);
  field("fluid viscosity", d.fluid_viscosity, 1);
  field("periodic_x", d.periodic_x, 1);
  field("x_min", d.x_min, 1);
  field("x_max", d.x_max, 1);
  field("friction", d.material.friction, 1);
  field("rolling friction", d.material.rolling_friction, 1);
  field("cohesion force", d.material.cohesion_force, 1);
  field("cohesion range", d.material.cohesion_range, 1);
  field("rolling length", d.material.rolling_length, 3);
  field("bond moment", d.material.bond_moment, 4);
  field("cohesion mode", d.cohesion, 1);
  field("bond time", d.bond_time, 1);
  field("dt", d.solver.dt, 1);
  field("tolerance", d.solver.tolerance, 1);
  field("min sweeps", d.solver.min_sweeps, 1);
  field("max sweeps", d.solver.max_sweeps, 1);
  field("velocity tolerance", d.solver.velocity_tolerance, 1);
  field("seed", d.solver.seed, 1);
  field("skin", d.solver.skin, 1);
  field("solver kernel", d.solver.kernel, 2);
  field("relaxation", d.solver.relaxation, 2);
  field("threads", d.solver.threads, 2);
  field("anderson", d.solver.anderson, 2);
  field("anderson_every", d.solver.anderson_every, 2);
  field("domains", d.solver.domains, 2);
}

template <class W, class F>
requires std::same_as<std::remove_const_t<W>, WallDef>
void for_each_field(W& w, F&& f) {
  f("wall shape", w.shape);
  f("point", w.point);
  f("normal", w.normal);
  f("end", w.end);
}

// The per-disc inputs, (discs x 1) each.
template <class M, class F>
requires std::same_as<std::remove_const_t<M>, ModelInputs>
void for_each_disc_input(M& m, F&& f) {
  f("radius", m.radius);
  f("density", m.density);
  f("motion", m.motion);
  f("can_bond", m.can_bond);
}

// The payload in order, up to the command's run data (the rest): the command's parts of `c`,
// then `model` and `state` (those of `c` when reading; the world's own when writing one).
template <class C, class M, class S, class F>
requires std::same_as<std::remove_const_t<C>, Checkpoint>
void for_each_part(C& c, M& model, S& state, std::uint32_t version, F&& f) {
  f("scene file", c.scene_file);
  f("scene text", c.scene_text);
  f("overrides", c.overrides);
  for_each_setting(model.def, version, f);
  f("walls", model.walls);
  for_each_disc_input(model, f);
  f("body index", c.body_index);
  for_each_field(state, f);
}

// ---- How each type is written and read --------------------------------------------------------

// Values each enum may hold.
template <class E>
constexpr std::uint8_t enum_values = 0;
template <>
constexpr std::uint8_t enum_values<CohesionMode> = 2;
template <>
constexpr std::uint8_t enum_values<SolverKernel> =
    static_cast<std::uint8_t>(std::size(solver_kernel_names));
template <>
constexpr std::uint8_t enum_values<Motion> = 2;
template <>
constexpr std::uint8_t enum_values<WallShape> = 2;

void put(Encoder& e, double v) {
  e.f64(v);
}
void put(Encoder& e, std::uint64_t v) {
  e.u64(v);
}
void put(Encoder& e, std::uint32_t v) {
  e.u32(v);
}
void put(Encoder& e, std::uint8_t v) {
  e.u8(v);
}
void put(Encoder& e, bool v) {
  e.u8(v ? 1 : 0);
}
void put(Encoder& e, int v) {
  e.i64(v);
}
void put(Encoder& e, Vec2 v) {
  e.vec2(v);
}
void put(Encoder& e, const std::string& s) {
  e.str(s);
}
template <class E>
requires std::is_enum_v<E>
void put(Encoder& e, E v) {
  e.u8(static_cast<std::uint8_t>(v));
}
void put(Encoder& e, const Rng& rng) {
  e.u64(rng.state_word());
  e.u64(rng.increment_word());
}
template <class T>
requires std::is_class_v<T>
void put(Encoder& e, const T& record) {
  for_each_field(record, [&e](const char*, const auto& field) { put(e, field); });
}
template <class T>
void put(Encoder& e, const std::vector<T>& list) {
  e.u64(list.size());
  for (const T& item : list)
    put(e, item);
}

// The fewest bytes an item of a list takes (bounds a list's length by the bytes left).
template <class T>
std::uint64_t min_bytes(const T& item) {
  if constexpr (std::is_same_v<T, Vec2>) {
    return 16;
  } else if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, int>) {
    return 8;
  } else if constexpr (std::is_enum_v<T> || std::is_arithmetic_v<T>) {
    return sizeof(T);
  } else {
    std::uint64_t n = 0;
    for_each_field(item, [&n](const char*, const auto& field) { n += min_bytes(field); });
    return n;
  }
}

void get(Decoder& in, double& v, const char*) {
  v = in.f64();
}
void get(Decoder& in, std::uint64_t& v, const char*) {
  v = in.u64();
}
void get(Decoder& in, std::uint32_t& v, const char*) {
  v = in.u32();
}
void get(Decoder& in, std::uint8_t& v, const char*) {
  v = in.u8();
}
void get(Decoder& in, bool& v, const char* name) {
  const std::uint8_t b = in.u8();
  if (b > 1) in.fail(std::string("bad ") + name + " flag");
  v = b == 1;
}
void get(Decoder& in, int& v, const char*) {
  v = in.i32_of_i64();
}
void get(Decoder& in, Vec2& v, const char*) {
  v = in.vec2();
}
void get(Decoder& in, std::string& s, const char*) {
  s = in.str();
}
template <class E>
requires std::is_enum_v<E>
void get(Decoder& in, E& v, const char* name) {
  const std::uint8_t b = in.u8();
  if (b >= enum_values<E>) in.fail(std::string("unknown ") + name);
  v = static_cast<E>(b);
}
void get(Decoder& in, Rng& rng, const char*) {
  const std::uint64_t word = in.u64();
  rng.restore(word, in.u64());
}
template <class T>
requires std::is_class_v<T>
void get(Decoder& in, T& record, const char*) {
  for_each_field(record, [&in](const char* name, auto& field) { get(in, field, name); });
  if constexpr (std::is_same_v<T, ContactMemory>) {
    if (record.bonded > 1) in.fail("bad bonded flag");
  }
}
template <class T>
void get(Decoder& in, std::vector<T>& list, const char* name) {
  const std::uint64_t n = in.count(min_bytes(T{}));
  list.clear();
  list.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    T item{};
    get(in, item, name);
    list.push_back(std::move(item));
  }
}

std::string encoded_settings(const WorldDef& def, std::uint32_t version) {
  Encoder e;
  for_each_setting(def, version, [&e](const char*, const auto& field) { put(e, field); });
  return std::move(e.out);
}

// Every per-disc array has the disc count, and every index names a body that exists.
void check_consistency(const Checkpoint& c, const Decoder& in) {
  const std::size_t n = c.model.radius.size();
  bool consistent = true;
  auto same_length = [&](const char*, const auto& array) {
    consistent = consistent && array.size() == n;
  };
  for_each_disc_input(c.model, same_length);
  for_each_disc_array(c.state, same_length);
  if (!consistent) in.fail("per-disc arrays of different lengths");
  for (const int b : c.body_index) {
    if (b < 0 || static_cast<std::size_t>(b) >= n) in.fail("a body index out of range");
  }
  for (const ContactMemory& m : c.state.contacts) {
    const bool wall = m.with_wall();
    if (m.a >= n || (!wall && m.b >= n) ||
        (wall && (m.b & ~ContactMemory::wall_flag) >= c.model.walls.size())) {
      in.fail("a contact names a body that does not exist");
    }
  }
}

}  // namespace

Checkpoint capture_world(const World& world) {
  Checkpoint c;
  c.model = world.inputs();
  c.state = world.state();
  return c;
}

World restore_world(const Checkpoint& c) {
  return World(c.model, c.state);
}

bool same_settings(const WorldDef& def, const Checkpoint& c) {
  return encoded_settings(def, c.version) == encoded_settings(c.model.def, c.version);
}

namespace {

// The header before a payload of `length` bytes, and the trailer after it.
std::string file_header(std::uint64_t length) {
  Encoder head;
  head.bytes(std::string_view(magic, sizeof magic));
  head.u32(checkpoint_version);
  head.u32(0);
  head.u64(length);
  return std::move(head.out);
}
std::string file_trailer(std::uint64_t checksum) {
  Encoder trailer;
  trailer.u64(checksum);
  return std::move(trailer.out);
}

// The whole file, handed to `write` in pieces: the header (with the payload's length, counted
// first), the payload streamed through its checksum, the checksum.
void encode_to(const Checkpoint& c, const ModelInputs& model, const State& state,
               const text::ByteSink& write) {
  Encoder count = Encoder::counting();
  for_each_part(c, model, state, checkpoint_version,
                [&count](const char*, const auto& part) { put(count, part); });
  write(file_header(count.size() + c.run_data.size()));

  std::uint64_t checksum = fnv1a_start;
  Encoder payload = Encoder::streaming([&](std::string_view piece) {
    checksum = fnv1a(piece, checksum);
    write(piece);
  });
  for_each_part(c, model, state, checkpoint_version,
                [&payload](const char*, const auto& part) { put(payload, part); });
  payload.bytes(c.run_data);
  payload.flush();
  write(file_trailer(checksum));
}

}  // namespace

std::string checkpoint_file_of_payload(std::string_view payload) {
  return file_header(payload.size()) + std::string(payload) + file_trailer(fnv1a(payload));
}

std::string encode_checkpoint(const Checkpoint& c) {
  std::string file;
  encode_to(c, c.model, c.state, [&file](std::string_view piece) { file.append(piece); });
  return file;
}

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& name) {
  Decoder head(bytes, name);
  if (bytes.size() < header_size + trailer_size ||
      std::memcmp(bytes.data(), magic, sizeof magic) != 0) {
    head.fail("missing the QSCHECK header");
  }
  Decoder header(bytes.substr(sizeof magic), name);
  const std::uint32_t version = header.u32();
  if (version < oldest_version || version > checkpoint_version) {
    throw InputError(name + ": checkpoint format version " + std::to_string(version) +
                     ", this quicksand reads versions " + std::to_string(oldest_version) + " to " +
                     std::to_string(checkpoint_version));
  }
  header.u32();
  const std::uint64_t length = header.u64();
  if (length != bytes.size() - header_size - trailer_size) head.fail("wrong length (truncated?)");
  const std::string_view payload = bytes.substr(header_size, length);
  Decoder trailer(bytes.substr(header_size + length), name);
  if (trailer.u64() != fnv1a(payload)) head.fail("checksum mismatch (the file is corrupt)");

  Decoder in(payload, name);
  Checkpoint c;
  c.version = version;
  for_each_part(c, c.model, c.state, version,
                [&in](const char* part, auto& value) { get(in, value, part); });
  c.run_data = in.rest();
  check_consistency(c, in);
  return c;
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  write_checkpoint(path, checkpoint, checkpoint.model, checkpoint.state);
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& rest,
                      const ModelInputs& model, const State& state) {
  text::write_file_atomic(
      path, [&](const text::ByteSink& write) { encode_to(rest, model, state, write); });
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  return decode_checkpoint(read_text_file(path), path.string());
}

}  // namespace qs::io
