// FNV-1a (64 bit) over every field that defines the state, field by field so that padding
// bytes never enter the hash.
#include <cstring>

#include "qs/world.h"

namespace qs {
namespace {

struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 0x100000001b3ULL;
    }
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  void vec(const std::vector<double>& v) {
    value(v.size());
    bytes(v.data(), v.size() * sizeof(double));
  }
  void vec(const std::vector<Vec2>& v) {
    value(v.size());
    for (const Vec2& x : v) {
      value(x.x);
      value(x.y);
    }
  }
};

}  // namespace

std::uint64_t hash_state(const State& state) {
  Fnv1a f;
  f.value(state.time);
  f.value(state.step);
  f.vec(state.position);
  f.vec(state.angle);
  f.vec(state.velocity);
  f.vec(state.angular_velocity);
  f.vec(state.force);
  f.vec(state.torque);
  f.value(state.contacts.size());
  for (const ContactMemory& c : state.contacts) {
    f.value(c.a);
    f.value(c.b);
    f.value(c.normal_force);
    f.value(c.tangential_force);
    f.value(c.rolling_torque);
    f.value(c.closed_time);
    f.value(c.bonded);
  }
  f.value(state.rng.state_word());
  f.value(state.rng.increment_word());
  return f.h;
}

}  // namespace qs
