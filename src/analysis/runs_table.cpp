// CSV reading for runs.csv and samples.csv (docs/analysis.md section 5).
#include "analysis/runs_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace qs::analysis {

namespace {

// Splits one line into fields; `"` quotes a field, `""` inside quotes is a quote.
std::vector<std::string> split_fields(std::string_view line, const std::string& where) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (quoted) throw TableError(where + ": unterminated quote");
  return fields;
}

// A table as header-indexed rows; `line` is the 1-based line number of each row.
struct Table {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> line;
};

Table parse_table(std::string_view text, const std::string& source,
                  const std::vector<std::string>& required) {
  Table t;
  std::size_t header_fields = 0;
  std::size_t number = 0;
  bool have_header = false;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    const std::string where = source + ":" + std::to_string(number);
    std::vector<std::string> fields = split_fields(line, where);
    if (!have_header) {
      have_header = true;
      header_fields = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (!t.column.emplace(fields[i], i).second) {
          throw TableError(where + ": column '" + fields[i] + "' appears twice");
        }
      }
      for (const std::string& name : required) {
        if (!t.column.count(name)) {
          throw TableError(where + ": missing column '" + name + "'");
        }
      }
      continue;
    }
    if (fields.size() != header_fields) {
      throw TableError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(header_fields));
    }
    t.rows.push_back(std::move(fields));
    t.line.push_back(number);
  }
  if (!have_header) throw TableError(source + ": empty table (no header)");
  return t;
}

class RowReader {
 public:
  RowReader(const Table& t, std::size_t row, const std::string& source)
      : table_(t), row_(row), source_(source) {}

  const std::string& text(const std::string& name) const {
    return table_.rows[row_][table_.column.at(name)];
  }
  std::string where(const std::string& name) const {
    return source_ + ":" + std::to_string(table_.line[row_]) + ": column '" + name + "'";
  }
  double number(const std::string& name) const {
    const std::string& s = text(name);
    double x = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(x)) {
      throw TableError(where(name) + ": '" + s + "' is not a finite number");
    }
    return x;
  }
  std::optional<double> optional_number(const std::string& name) const {
    if (text(name).empty()) return std::nullopt;
    return number(name);
  }
  template <class Integer>
  Integer integer(const std::string& name) const {
    const std::string& s = text(name);
    Integer x = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
      throw TableError(where(name) + ": '" + s + "' is not an integer in range");
    }
    return x;
  }
  bool boolean(const std::string& name) const {
    const std::string& s = text(name);
    if (s == "true" || s == "1") return true;
    if (s == "false" || s == "0") return false;
    throw TableError(where(name) + ": '" + s + "' is not true/false/1/0");
  }

 private:
  const Table& table_;
  std::size_t row_;
  const std::string& source_;
};

std::string read_whole(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TableError(path.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

const std::vector<std::string>& run_columns() {
  static const std::vector<std::string> names = {
      "density_label", "target_volume_fraction", "volume_fraction",       "sample_seed",
      "intruder_x",    "force_over_cohesion",    "depth_weight_fraction", "average_velocity",
      "has_plateau",   "reached_floor",          "bonds_broken",          "run_dir"};
  return names;
}

const std::vector<std::string>& sample_columns() {
  static const std::vector<std::string> names = {"sample_seed", "volume_fraction_max",
                                                 "volume_fraction_min", "bond_number"};
  return names;
}

std::vector<RunRecord> parse_runs_csv(std::string_view text, const std::string& source) {
  const Table t = parse_table(text, source, run_columns());
  std::vector<RunRecord> runs;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const RowReader r(t, i, source);
    RunRecord rec;
    rec.density_label = r.text("density_label");
    if (rec.density_label.empty()) throw TableError(r.where("density_label") + ": empty");
    rec.target_volume_fraction = r.optional_number("target_volume_fraction");
    rec.volume_fraction = r.number("volume_fraction");
    rec.sample_seed = r.integer<std::uint64_t>("sample_seed");
    rec.intruder_x = r.number("intruder_x");
    rec.force_over_cohesion = r.number("force_over_cohesion");
    rec.depth_weight_fraction = r.number("depth_weight_fraction");
    rec.average_velocity = r.optional_number("average_velocity");
    rec.has_plateau = r.boolean("has_plateau");
    rec.reached_floor = r.boolean("reached_floor");
    rec.bonds_broken = r.integer<std::int64_t>("bonds_broken");
    rec.run_dir = r.text("run_dir");
    if (rec.has_plateau && !rec.average_velocity) {
      throw TableError(r.where("average_velocity") + ": empty, but has_plateau is true");
    }
    runs.push_back(std::move(rec));
  }
  return runs;
}

std::vector<SampleRecord> parse_samples_csv(std::string_view text, const std::string& source) {
  const Table t = parse_table(text, source, sample_columns());
  std::vector<SampleRecord> samples;
  std::set<std::uint64_t> seen;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const RowReader r(t, i, source);
    SampleRecord s;
    s.sample_seed = r.integer<std::uint64_t>("sample_seed");
    s.volume_fraction_max = r.number("volume_fraction_max");
    s.volume_fraction_min = r.number("volume_fraction_min");
    s.bond_number = r.number("bond_number");
    if (!seen.insert(s.sample_seed).second) {
      throw TableError(r.where("sample_seed") + ": seed " + std::to_string(s.sample_seed) +
                       " appears twice");
    }
    samples.push_back(s);
  }
  return samples;
}

std::vector<RunRecord> read_runs_csv(const std::filesystem::path& path) {
  return parse_runs_csv(read_whole(path), path.string());
}

std::vector<SampleRecord> read_samples_csv(const std::filesystem::path& path) {
  return parse_samples_csv(read_whole(path), path.string());
}

RunResult to_run_result(const RunRecord& record) {
  RunResult r;
  r.density_label = record.density_label;
  r.volume_fraction = record.volume_fraction;
  r.force_over_cohesion = record.force_over_cohesion;
  r.depth_weight_fraction = record.depth_weight_fraction;
  r.has_plateau = record.has_plateau && record.average_velocity.has_value();
  r.average_velocity = record.average_velocity.value_or(0.0);
  r.reached_floor = record.reached_floor;
  return r;
}

}  // namespace qs::analysis
