// FNV-1a (64 bit) over every field that defines the state (qs/fields.h), field by field so that
// padding bytes never enter the hash: scalars as their bytes, a list as its length (std::size_t)
// then its items, the generator as its two words.
#include "qs/diagnostics.h"
#include "qs/fields.h"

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
  requires std::is_arithmetic_v<T>
  void add(const T& v) { bytes(&v, sizeof v); }
  void add(Vec2 v) {
    add(v.x);
    add(v.y);
  }
  void add(const Rng& rng) {
    add(rng.state_word());
    add(rng.increment_word());
  }
  void add(const ContactMemory& c) {
    for_each_field(c, [this](const char*, const auto& field) { add(field); });
  }
  template <class T>
  void add(const std::vector<T>& list) {
    add(list.size());
    for (const T& item : list)
      add(item);
  }
};

}  // namespace

std::uint64_t hash_state(const State& state) {
  Fnv1a f;
  for_each_field(state, [&f](const char*, const auto& field) { f.add(field); });
  return f.h;
}

}  // namespace qs
