#include "io/checkpoint.h"

#include <bit>
#include <cstring>
#include <limits>

#include "io/error.h"
#include "io/files.h"
#include "io/scene.h"

namespace qs::io {
namespace {

// The engine's types are checked by tests/io/checkpoint_test.cpp (a round trip compares whole
// States, so a new State field that is not written fails there); WorldDef fields that the format
// does not know come from the scene, which resume parses again.
static_assert(sizeof(RunProgress) == 136, "RunProgress changed: update the checkpoint format");

constexpr char magic[8] = {'Q', 'S', 'C', 'H', 'E', 'C', 'K', '\n'};
constexpr std::size_t header_size = 24;  // magic, version, reserved, payload length
constexpr std::size_t trailer_size = 8;  // checksum

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

class Encoder {
 public:
  std::string out;
  void u8(std::uint8_t v) { out += static_cast<char>(v); }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k)
      u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k)
      u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void vec2(Vec2 v) {
    f64(v.x);
    f64(v.y);
  }
  void str(std::string_view s) {
    u64(s.size());
    out.append(s);
  }
  template <class T, class F>
  void list(const std::vector<T>& v, F&& each) {
    u64(v.size());
    for (const T& x : v)
      each(x);
  }
};

class Decoder {
 public:
  Decoder(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(bytes_[at_++]);
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
      v |= std::uint32_t{u8()} << (8 * k);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v |= std::uint64_t{u8()} << (8 * k);
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  int i32_of_i64() {
    const std::int64_t v = i64();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      fail("an integer out of range");
    }
    return static_cast<int>(v);
  }
  double f64() { return std::bit_cast<double>(u64()); }
  Vec2 vec2() {
    const double x = f64();
    return {x, f64()};
  }
  std::string str() {
    const std::uint64_t n = count(1);
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  // A list length, checked against the bytes left (each element takes at least `min_bytes`).
  std::uint64_t count(std::uint64_t min_bytes) {
    const std::uint64_t n = u64();
    if (n > (bytes_.size() - at_) / min_bytes) fail("a list is longer than the file");
    return n;
  }
  bool done() const { return at_ == bytes_.size(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(name_ + ": not a valid checkpoint: " + what);
  }

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - at_ < n) fail("truncated");
  }
  std::string_view bytes_;
  const std::string& name_;
  std::size_t at_ = 0;
};

void encode_def(Encoder& e, const WorldDef& d) {
  e.vec2(d.gravity);
  e.f64(d.fluid_density);
  e.f64(d.fluid_viscosity);
  e.u8(d.periodic_x ? 1 : 0);
  e.f64(d.x_min);
  e.f64(d.x_max);
  e.f64(d.material.friction);
  e.f64(d.material.rolling_friction);
  e.f64(d.material.cohesion_force);
  e.f64(d.material.cohesion_range);
  e.u8(static_cast<std::uint8_t>(d.cohesion));
  e.f64(d.bond_time);
  e.f64(d.solver.dt);
  e.f64(d.solver.tolerance);
  e.i64(d.solver.min_sweeps);
  e.i64(d.solver.max_sweeps);
  e.f64(d.solver.velocity_tolerance);
  e.u64(d.solver.seed);
  e.f64(d.solver.skin);
}

WorldDef decode_def(Decoder& in) {
  WorldDef d;
  d.gravity = in.vec2();
  d.fluid_density = in.f64();
  d.fluid_viscosity = in.f64();
  const std::uint8_t periodic = in.u8();
  if (periodic > 1) in.fail("bad periodic_x flag");
  d.periodic_x = periodic == 1;
  d.x_min = in.f64();
  d.x_max = in.f64();
  d.material.friction = in.f64();
  d.material.rolling_friction = in.f64();
  d.material.cohesion_force = in.f64();
  d.material.cohesion_range = in.f64();
  const std::uint8_t mode = in.u8();
  if (mode > 1) in.fail("unknown cohesion mode");
  d.cohesion = static_cast<CohesionMode>(mode);
  d.bond_time = in.f64();
  d.solver.dt = in.f64();
  d.solver.tolerance = in.f64();
  d.solver.min_sweeps = in.i32_of_i64();
  d.solver.max_sweeps = in.i32_of_i64();
  d.solver.velocity_tolerance = in.f64();
  d.solver.seed = in.u64();
  d.solver.skin = in.f64();
  return d;
}

void encode_state(Encoder& e, const State& s) {
  e.f64(s.time);
  e.u64(s.step);
  e.list(s.position, [&](Vec2 v) { e.vec2(v); });
  e.list(s.angle, [&](double v) { e.f64(v); });
  e.list(s.velocity, [&](Vec2 v) { e.vec2(v); });
  e.list(s.angular_velocity, [&](double v) { e.f64(v); });
  e.list(s.force, [&](Vec2 v) { e.vec2(v); });
  e.list(s.torque, [&](double v) { e.f64(v); });
  e.list(s.contacts, [&](const ContactMemory& c) {
    e.u32(c.a);
    e.u32(c.b);
    e.f64(c.normal_force);
    e.f64(c.tangential_force);
    e.f64(c.rolling_torque);
    e.f64(c.closed_time);
    e.u8(c.bonded);
  });
  e.u64(s.rng.state_word());
  e.u64(s.rng.increment_word());
}

template <class T, class F>
std::vector<T> decode_list(Decoder& in, std::uint64_t min_bytes, F&& each) {
  const std::uint64_t n = in.count(min_bytes);
  std::vector<T> v;
  v.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i)
    v.push_back(each());
  return v;
}

State decode_state(Decoder& in) {
  State s;
  s.time = in.f64();
  s.step = in.u64();
  s.position = decode_list<Vec2>(in, 16, [&] { return in.vec2(); });
  s.angle = decode_list<double>(in, 8, [&] { return in.f64(); });
  s.velocity = decode_list<Vec2>(in, 16, [&] { return in.vec2(); });
  s.angular_velocity = decode_list<double>(in, 8, [&] { return in.f64(); });
  s.force = decode_list<Vec2>(in, 16, [&] { return in.vec2(); });
  s.torque = decode_list<double>(in, 8, [&] { return in.f64(); });
  s.contacts = decode_list<ContactMemory>(in, 41, [&] {
    ContactMemory c;
    c.a = in.u32();
    c.b = in.u32();
    c.normal_force = in.f64();
    c.tangential_force = in.f64();
    c.rolling_torque = in.f64();
    c.closed_time = in.f64();
    c.bonded = in.u8();
    return c;
  });
  const std::uint64_t word = in.u64();
  s.rng.restore(word, in.u64());
  return s;
}

void encode_progress(Encoder& e, const RunProgress& p) {
  e.u64(p.settled_steps);
  e.u64(p.series_bytes);
  e.list(p.frames, [&](const FrameRecord& f) {
    e.u64(f.step);
    e.f64(f.time);
  });
  e.u64(p.images);
  e.u64(p.sweeps_total);
  e.u64(p.capped_steps);
  e.i64(p.sweeps_max);
  e.f64(p.max_overlap);
  e.u64(p.bonds_formed);
  e.u64(p.bonds_broken);
  e.f64(p.wall_seconds);
  for (const double v : p.view)
    e.f64(v);
}

RunProgress decode_progress(Decoder& in) {
  RunProgress p;
  p.settled_steps = in.u64();
  p.series_bytes = in.u64();
  p.frames = decode_list<FrameRecord>(in, 16, [&] {
    FrameRecord f;
    f.step = in.u64();
    f.time = in.f64();
    return f;
  });
  p.images = in.u64();
  p.sweeps_total = in.u64();
  p.capped_steps = in.u64();
  p.sweeps_max = in.i64();
  p.max_overlap = in.f64();
  p.bonds_formed = in.u64();
  p.bonds_broken = in.u64();
  p.wall_seconds = in.f64();
  for (double& v : p.view)
    v = in.f64();
  return p;
}

}  // namespace

bool operator==(const FrameRecord& a, const FrameRecord& b) {
  return a.step == b.step && a.time == b.time;
}

Checkpoint capture_world(const World& world) {
  const Model& m = world.model();
  Checkpoint c;
  c.def = m.def;
  c.walls = m.walls;
  c.radius = m.radius;
  c.density = m.density;
  c.motion = m.motion;
  c.can_bond = m.can_bond;
  c.state = world.state();
  return c;
}

bool same_settings(const WorldDef& a, const WorldDef& b) {
  Encoder ea, eb;
  encode_def(ea, a);
  encode_def(eb, b);
  return ea.out == eb.out;
}

World restore_world(const Checkpoint& c) {
  World world(c.def);
  for (const WallDef& w : c.walls)
    world.add_wall(w);
  for (std::size_t i = 0; i < c.radius.size(); ++i) {
    DiscDef d;
    d.radius = c.radius[i];
    d.density = c.density[i];
    d.motion = c.motion[i];
    d.can_bond = c.can_bond[i] != 0;
    world.add_disc(d);
  }
  world.mutable_state() = c.state;
  return world;
}

std::string encode_checkpoint(const Checkpoint& c) {
  Encoder e;
  e.str(c.scene_file);
  e.str(c.scene_text);
  e.list(c.overrides, [&](const std::string& s) { e.str(s); });
  encode_def(e, c.def);
  e.list(c.walls, [&](const WallDef& w) {
    e.u8(static_cast<std::uint8_t>(w.shape));
    e.vec2(w.point);
    e.vec2(w.normal);
    e.vec2(w.end);
  });
  e.list(c.radius, [&](double v) { e.f64(v); });
  e.list(c.density, [&](double v) { e.f64(v); });
  e.list(c.motion, [&](Motion v) { e.u8(static_cast<std::uint8_t>(v)); });
  e.list(c.can_bond, [&](std::uint8_t v) { e.u8(v); });
  e.list(c.body_index, [&](int v) { e.i64(v); });
  encode_state(e, c.state);
  encode_progress(e, c.progress);

  Encoder file;
  file.out.append(magic, sizeof magic);
  file.u32(checkpoint_version);
  file.u32(0);
  file.u64(e.out.size());
  file.out += e.out;
  file.u64(fnv1a(e.out));
  return std::move(file.out);
}

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& name) {
  Decoder head(bytes, name);
  if (bytes.size() < header_size + trailer_size ||
      std::memcmp(bytes.data(), magic, sizeof magic) != 0) {
    head.fail("missing the QSCHECK header");
  }
  Decoder header(bytes.substr(sizeof magic), name);
  const std::uint32_t version = header.u32();
  if (version != checkpoint_version) {
    throw InputError(name + ": checkpoint format version " + std::to_string(version) +
                     ", this quicksand reads version " + std::to_string(checkpoint_version));
  }
  header.u32();
  const std::uint64_t length = header.u64();
  if (length != bytes.size() - header_size - trailer_size) head.fail("wrong length (truncated?)");
  const std::string_view payload = bytes.substr(header_size, length);
  Decoder trailer(bytes.substr(header_size + length), name);
  if (trailer.u64() != fnv1a(payload)) head.fail("checksum mismatch (the file is corrupt)");

  Decoder in(payload, name);
  Checkpoint c;
  c.scene_file = in.str();
  c.scene_text = in.str();
  c.overrides = decode_list<std::string>(in, 8, [&] { return in.str(); });
  c.def = decode_def(in);
  c.walls = decode_list<WallDef>(in, 49, [&] {
    WallDef w;
    const std::uint8_t shape = in.u8();
    if (shape > 1) in.fail("unknown wall shape");
    w.shape = static_cast<WallShape>(shape);
    w.point = in.vec2();
    w.normal = in.vec2();
    w.end = in.vec2();
    return w;
  });
  c.radius = decode_list<double>(in, 8, [&] { return in.f64(); });
  c.density = decode_list<double>(in, 8, [&] { return in.f64(); });
  c.motion = decode_list<Motion>(in, 1, [&] {
    const std::uint8_t m = in.u8();
    if (m > 1) in.fail("unknown motion");
    return static_cast<Motion>(m);
  });
  c.can_bond = decode_list<std::uint8_t>(in, 1, [&] { return in.u8(); });
  c.body_index = decode_list<int>(in, 8, [&] { return in.i32_of_i64(); });
  c.state = decode_state(in);
  c.progress = decode_progress(in);
  if (!in.done()) in.fail("unexpected bytes after the data");

  const std::size_t n = c.radius.size();
  const State& s = c.state;
  const bool consistent = c.density.size() == n && c.motion.size() == n && c.can_bond.size() == n &&
                          s.position.size() == n && s.angle.size() == n && s.velocity.size() == n &&
                          s.angular_velocity.size() == n && s.force.size() == n &&
                          s.torque.size() == n;
  if (!consistent) in.fail("per-disc arrays of different lengths");
  for (const int b : c.body_index) {
    if (b < 0 || static_cast<std::size_t>(b) >= n) in.fail("a body index out of range");
  }
  for (const ContactMemory& m : s.contacts) {
    const bool wall = m.with_wall();
    if (m.a >= n || (!wall && m.b >= n) ||
        (wall && (m.b & ~ContactMemory::wall_flag) >= c.walls.size())) {
      in.fail("a contact names a body that does not exist");
    }
  }
  return c;
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  write_file_atomic(path, encode_checkpoint(checkpoint));
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  return decode_checkpoint(read_text_file(path), path.string());
}

}  // namespace qs::io
