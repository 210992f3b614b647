// The little-endian binary encoding of checkpoints (docs/scene-format.md, "checkpoint.qsc"):
// integers little-endian, doubles as their IEEE-754 bit patterns (u64), strings and lists as a
// u64 count followed by the items. The decoder trusts nothing: every read is bounded by the bytes
// left, and a failure is an InputError naming the file.
#pragma once

#include <bit>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/error.h"
#include "qs/vec2.h"

namespace qs::io {

class Encoder {
 public:
  std::string out;
  // An encoder that writes nothing and counts the bytes it would write, to reserve them first.
  static Encoder counting() {
    Encoder e;
    e.counting_ = true;
    return e;
  }
  // An encoder that hands its bytes to `sink` whenever about `chunk` of them are held, so that a
  // large state is written without being held whole; flush() hands the rest.
  static Encoder streaming(std::function<void(std::string_view)> sink,
                           std::size_t chunk = std::size_t{1} << 20) {
    Encoder e;
    e.sink_ = std::move(sink);
    e.chunk_ = chunk;
    e.out.reserve(chunk + 64);
    return e;
  }
  // The bytes held or counted (a streaming encoder: since its last flush).
  std::size_t size() const { return counting_ ? counted_ : out.size(); }
  void flush() {
    if (sink_ && !out.empty()) sink_(out);
    out.clear();
  }
  void u8(std::uint8_t v) {
    if (counting_) {
      ++counted_;
    } else {
      out += static_cast<char>(v);
      if (sink_ && out.size() >= chunk_) flush();
    }
  }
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
    bytes(s);
  }
  // Raw bytes, without a count.
  void bytes(std::string_view s) {
    if (counting_) {
      counted_ += s.size();
    } else if (sink_ && out.size() + s.size() >= chunk_) {
      flush();
      sink_(s);
    } else {
      out.append(s);
    }
  }

 private:
  bool counting_ = false;
  std::size_t counted_ = 0;
  std::function<void(std::string_view)> sink_;
  std::size_t chunk_ = 0;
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
  // The bytes not read yet, which are then read.
  std::string_view rest() {
    const std::string_view r = bytes_.substr(at_);
    at_ = bytes_.size();
    return r;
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

}  // namespace qs::io
