// A checked view of one TOML table: each read names its key, checks type and range, records the
// value it settled on (default included) into a "resolved" table, and finish() rejects every key
// that was not read, with a "did you mean" suggestion. Used only by scene_parse.cpp; kept apart so
// that toml++ stays out of every other header.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "qs/vec2.h"
#include "text/json.h"

namespace qs::io {

struct Override;

// Parses TOML text (which must be ASCII outside strings) named `name` in messages, and applies
// the --set overrides in order. Throws InputError naming the place.
toml::table parse_toml_document(std::string_view text, const std::string& name,
                                std::span<const Override> overrides);

// A TOML value as JSON, by the project's JSON rules (text/json.h): an infinite float is null.
// Dates and times, which the project's files do not use, become their TOML text.
text::Json toml_to_json(const toml::node& node);

// "file:line:column" of a node, or the "--set key=value" text for an override.
std::string describe_source(const toml::source_region& source, const std::string& fallback);
// "a string", "an integer", ... for messages.
std::string describe_type(const toml::node& node);

// An interval of accepted numbers.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool allow_infinite = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  // > 0, and `inf` too: a time that may be "never" (tau_bond).
  static Range positive_or_infinite() {
    return {0.0, std::numeric_limits<double>::infinity(), true, false, true};
  }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range any() { return {}; }
  bool contains(double x) const;
  std::string describe() const;  // "a number > 0", "a number in [0, 1]"
};

class TableReader {
 public:
  // `prefix` is the key path of this table ("solver", "particles[0]"); `where` names the table's
  // place for messages about missing keys.
  TableReader(const toml::table& table, std::string prefix, std::string where,
              toml::table& resolved);

  std::string key_path(std::string_view key) const;
  const std::string& where() const { return where_; }
  bool has(std::string_view key) const { return table_.contains(key); }

  // Marks `key` as known and returns its node, or null when absent.
  const toml::node* find(std::string_view key);

  double number(std::string_view key, double fallback, const Range& range);
  std::optional<double> optional_number(std::string_view key, const Range& range);
  double required_number(std::string_view key, const Range& range, std::string_view hint = {});
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi);
  std::optional<std::int64_t> optional_integer(std::string_view key, std::int64_t lo,
                                               std::int64_t hi);
  std::int64_t required_integer(std::string_view key, std::int64_t lo, std::int64_t hi);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string_view fallback);
  std::optional<std::string> optional_string(std::string_view key);
  // One of `options`; `fallback` empty makes the key required.
  std::string choice(std::string_view key, std::string_view fallback,
                     std::span<const std::string> options);
  // An array of exactly `n` finite numbers.
  std::vector<double> numbers(std::string_view key, std::size_t n);
  Vec2 vec2(std::string_view key, Vec2 fallback);
  Vec2 required_vec2(std::string_view key);

  // A sub-table (absent: an empty one), read by the returned reader.
  TableReader table(std::string_view key);
  // An array of tables ([[key]]); absent: empty.
  std::vector<TableReader> tables(std::string_view key);

  // Records a value the caller computed (e.g. a derived default) in the resolved table.
  template <class T>
  void record(std::string_view key, T&& value) {
    resolved_.insert_or_assign(key, std::forward<T>(value));
  }

  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  [[noreturn]] void fail_missing(std::string_view key, std::string_view hint = {}) const;
  // Rejects keys that no read asked for.
  void finish() const;

 private:
  const toml::node& require(std::string_view key, std::string_view hint = {});
  double to_number(std::string_view key, const toml::node& node, const Range& range) const;
  std::int64_t to_integer(std::string_view key, const toml::node& node, std::int64_t lo,
                          std::int64_t hi) const;

  const toml::table& table_;
  std::string prefix_;
  std::string where_;
  toml::table& resolved_;
  std::vector<std::string> known_;
};

}  // namespace qs::io
