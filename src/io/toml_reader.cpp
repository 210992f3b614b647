#include "io/toml_reader.h"

#include <cmath>
#include <sstream>

#include "io/error.h"
#include "text/json.h"
#include "text/numbers.h"

namespace qs::io {
namespace {

const toml::table& empty_table() {
  static const toml::table empty;
  return empty;
}

std::string quoted_value(const toml::node& node) {
  if (const auto* s = node.as_string()) return "'" + s->get() + "'";
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return text::format_number(f->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  return describe_type(node);
}

}  // namespace

std::string describe_source(const toml::source_region& source, const std::string& fallback) {
  if (!source.path || source.path->empty()) return fallback;
  const std::string& path = *source.path;
  if (path.starts_with("--set ")) return path;
  if (source.begin.line == 0) return path;
  return path + ":" + std::to_string(source.begin.line) + ":" + std::to_string(source.begin.column);
}

std::string describe_type(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

bool Range::contains(double x) const {
  if (std::isnan(x)) return false;
  if (std::isinf(x) && !allow_infinite) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  std::string s = allow_infinite ? "a number" : "a finite number";
  if (has_lo && has_hi) {
    s += " in ";
    s += lo_open ? "(" : "[";
    s += text::format_number(lo) + ", " + text::format_number(hi);
    s += hi_open ? ")" : "]";
  } else if (has_lo) {
    s += lo_open ? " > " : " >= ";
    s += text::format_number(lo);
  } else if (has_hi) {
    s += hi_open ? " < " : " <= ";
    s += text::format_number(hi);
  }
  return s;
}

TableReader::TableReader(const toml::table& table, std::string prefix, std::string where,
                         toml::table& resolved)
    : table_(table), prefix_(std::move(prefix)), where_(std::move(where)), resolved_(resolved) {}

std::string TableReader::key_path(std::string_view key) const {
  if (prefix_.empty()) return std::string(key);
  return prefix_ + "." + std::string(key);
}

const toml::node* TableReader::find(std::string_view key) {
  known_.emplace_back(key);
  return table_.get(key);
}

void TableReader::fail(std::string_view key, const std::string& what) const {
  const toml::node* node = table_.get(key);
  const std::string place = node != nullptr ? describe_source(node->source(), where_) : where_;
  throw InputError(place + ": " + key_path(key) + ": " + what);
}

void TableReader::fail_missing(std::string_view key, std::string_view hint) const {
  std::string message = where_ + ": missing required key '" + key_path(key) + "'";
  if (!hint.empty()) message += " (" + std::string(hint) + ")";
  throw InputError(message);
}

const toml::node& TableReader::require(std::string_view key, std::string_view hint) {
  const toml::node* node = find(key);
  if (node == nullptr) fail_missing(key, hint);
  return *node;
}

double TableReader::to_number(std::string_view key, const toml::node& node,
                              const Range& range) const {
  double x = 0.0;
  if (const auto* i = node.as_integer()) {
    x = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    x = f->get();
  } else {
    std::string got = describe_type(node);
    if (node.is_string()) got.append(" ").append(quoted_value(node));
    fail(key, "expected " + range.describe() + ", got " + got);
  }
  if (!range.contains(x))
    fail(key, "expected " + range.describe() + ", got " + text::format_number(x));
  return x;
}

std::int64_t TableReader::to_integer(std::string_view key, const toml::node& node, std::int64_t lo,
                                     std::int64_t hi) const {
  const auto* i = node.as_integer();
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (i == nullptr) fail(key, "expected " + expected + ", got " + quoted_value(node));
  if (i->get() < lo || i->get() > hi) {
    fail(key, "expected " + expected + ", got " + std::to_string(i->get()));
  }
  return i->get();
}

double TableReader::number(std::string_view key, double fallback, const Range& range) {
  const toml::node* node = find(key);
  const double x = node != nullptr ? to_number(key, *node, range) : fallback;
  record(key, x);
  return x;
}

std::optional<double> TableReader::optional_number(std::string_view key, const Range& range) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  const double x = to_number(key, *node, range);
  record(key, x);
  return x;
}

double TableReader::required_number(std::string_view key, const Range& range,
                                    std::string_view hint) {
  const double x = to_number(key, require(key, hint), range);
  record(key, x);
  return x;
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                  std::int64_t hi) {
  const toml::node* node = find(key);
  const std::int64_t x = node != nullptr ? to_integer(key, *node, lo, hi) : fallback;
  record(key, x);
  return x;
}

std::optional<std::int64_t> TableReader::optional_integer(std::string_view key, std::int64_t lo,
                                                          std::int64_t hi) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  const std::int64_t x = to_integer(key, *node, lo, hi);
  record(key, x);
  return x;
}

std::int64_t TableReader::required_integer(std::string_view key, std::int64_t lo, std::int64_t hi) {
  const std::int64_t x = to_integer(key, require(key), lo, hi);
  record(key, x);
  return x;
}

bool TableReader::boolean(std::string_view key, bool fallback) {
  const toml::node* node = find(key);
  bool x = fallback;
  if (node != nullptr) {
    const auto* b = node->as_boolean();
    if (b == nullptr) fail(key, "expected true or false, got " + quoted_value(*node));
    x = b->get();
  }
  record(key, x);
  return x;
}

std::optional<std::string> TableReader::optional_string(std::string_view key) {
  const toml::node* node = find(key);
  if (node == nullptr) return std::nullopt;
  const auto* s = node->as_string();
  if (s == nullptr) fail(key, "expected a string, got " + quoted_value(*node));
  record(key, s->get());
  return s->get();
}

std::string TableReader::string(std::string_view key, std::string_view fallback) {
  if (auto s = optional_string(key)) return *s;
  record(key, std::string(fallback));
  return std::string(fallback);
}

std::string TableReader::choice(std::string_view key, std::string_view fallback,
                                std::span<const std::string> options) {
  std::string list;
  for (std::size_t i = 0; i < options.size(); ++i)
    list += (i > 0 ? ", '" : "'") + options[i] + "'";
  const toml::node* node = find(key);
  if (node == nullptr) {
    if (fallback.empty()) fail_missing(key, "one of " + list);
    record(key, std::string(fallback));
    return std::string(fallback);
  }
  const auto* s = node->as_string();
  if (s == nullptr) fail(key, "expected one of " + list + ", got " + quoted_value(*node));
  for (const std::string& option : options) {
    if (s->get() == option) {
      record(key, option);
      return option;
    }
  }
  const std::string match = closest_match(s->get(), options);
  fail(key, "expected one of " + list + ", got '" + s->get() + "'" +
                (match.empty() ? "" : " (did you mean '" + match + "'?)"));
}

std::vector<double> TableReader::numbers(std::string_view key, std::size_t n) {
  const toml::node& node = require(key);
  const auto* array = node.as_array();
  const std::string expected = "an array of " + std::to_string(n) + " finite numbers";
  if (array == nullptr) fail(key, "expected " + expected + ", got " + quoted_value(node));
  if (array->size() != n) {
    fail(key, "expected " + expected + ", got " + std::to_string(array->size()) + " values");
  }
  std::vector<double> out;
  toml::array resolved;
  for (const toml::node& element : *array) {
    double x = 0.0;
    if (const auto* i = element.as_integer()) {
      x = static_cast<double>(i->get());
    } else if (const auto* f = element.as_floating_point()) {
      x = f->get();
    } else {
      fail(key, "expected " + expected + ", got " + quoted_value(element) + " in the array");
    }
    if (!std::isfinite(x)) fail(key, "expected " + expected + ", got " + text::format_number(x));
    out.push_back(x);
    resolved.push_back(x);
  }
  record(key, std::move(resolved));
  return out;
}

Vec2 TableReader::vec2(std::string_view key, Vec2 fallback) {
  if (!has(key)) {
    find(key);
    record(key, toml::array{fallback.x, fallback.y});
    return fallback;
  }
  return required_vec2(key);
}

Vec2 TableReader::required_vec2(std::string_view key) {
  const std::vector<double> v = numbers(key, 2);
  return {v[0], v[1]};
}

TableReader TableReader::table(std::string_view key) {
  const toml::node* node = find(key);
  const std::string path = key_path(key);
  auto [it, inserted] = resolved_.insert_or_assign(key, toml::table{});
  toml::table& resolved_child = *it->second.as_table();
  if (node == nullptr) return TableReader(empty_table(), path, where_, resolved_child);
  const auto* child = node->as_table();
  if (child == nullptr) fail(key, "expected a table, got " + quoted_value(*node));
  return TableReader(*child, path, describe_source(child->source(), where_) + " [" + path + "]",
                     resolved_child);
}

std::vector<TableReader> TableReader::tables(std::string_view key) {
  const toml::node* node = find(key);
  std::vector<TableReader> out;
  if (node == nullptr) return out;
  const auto* array = node->as_array();
  if (array == nullptr) {
    fail(key,
         "expected an array of tables ([[" + key_path(key) + "]]), got " + quoted_value(*node));
  }
  auto [it, inserted] = resolved_.insert_or_assign(key, toml::array{});
  toml::array& resolved_array = *it->second.as_array();
  for (std::size_t i = 0; i < array->size(); ++i) {
    resolved_array.push_back(toml::table{});
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    const std::string path = key_path(key) + "[" + std::to_string(i) + "]";
    const auto* child = element.as_table();
    if (child == nullptr) {
      throw InputError(describe_source(element.source(), where_) + ": " + path +
                       ": expected a table, got " + quoted_value(element));
    }
    out.emplace_back(*child, path, describe_source(child->source(), where_) + " [" + path + "]",
                     *resolved_array.get(i)->as_table());
  }
  return out;
}

void TableReader::finish() const {
  for (const auto& [key, node] : table_) {
    const std::string_view name = key.str();
    bool known = false;
    for (const std::string& k : known_)
      known = known || k == name;
    if (known) continue;
    std::string message = describe_source(key.source(), where_);
    if (message == where_) message = describe_source(node.source(), where_);
    throw InputError(message + ": unknown key '" + key_path(name) + "' (" + suggest(name, known_) +
                     ")");
  }
}

text::Json toml_to_json(const toml::node& node) {
  if (const toml::table* t = node.as_table()) {
    text::Json object = text::Json::object();
    for (const auto& [key, value] : *t)
      object[std::string(key.str())] = toml_to_json(value);
    return object;
  }
  if (const toml::array* a = node.as_array()) {
    text::Json array = text::Json::array();
    for (const toml::node& value : *a)
      array.push_back(toml_to_json(value));
    return array;
  }
  if (const auto* v = node.as_string()) return v->get();
  if (const auto* v = node.as_integer()) return v->get();
  if (const auto* v = node.as_floating_point()) return v->get();
  if (const auto* v = node.as_boolean()) return v->get();
  std::ostringstream other;
  node.visit([&](const auto& value) { other << value; });
  return other.str();
}

}  // namespace qs::io
