// runs.csv and samples.csv, written by the study and read by the analysis (docs/analysis.md
// section 5). Each table is one list of columns below; its header, its writer and its reader all
// follow that list, so that a column cannot be added to one and forgotten in another.
#include "analysis/runs_table.h"

#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "text/csv.h"
#include "text/files.h"

namespace qs::analysis {

namespace {

std::string place(const std::string& source, std::size_t line, const std::string& column) {
  return source + ":" + std::to_string(line) + ": column '" + column + "'";
}

// One field of a row being read; its conversions name the place on error.
class Field {
 public:
  Field(const std::string& text, const std::string& source, std::size_t line, const char* column)
      : text_(text), source_(source), line_(line), column_(column) {}

  const std::string& text() const { return text_; }
  const std::string& non_empty_text() const {
    if (text_.empty()) fail("empty");
    return text_;
  }
  double number() const {
    double x = 0.0;
    const auto r = std::from_chars(text_.data(), text_.data() + text_.size(), x);
    if (text_.empty() || r.ec != std::errc() || r.ptr != text_.data() + text_.size() ||
        !std::isfinite(x)) {
      fail("'" + text_ + "' is not a finite number");
    }
    return x;
  }
  std::optional<double> optional_number() const {
    if (text_.empty()) return std::nullopt;
    return number();
  }
  template <class Integer>
  Integer integer() const {
    Integer x = 0;
    const auto r = std::from_chars(text_.data(), text_.data() + text_.size(), x);
    if (text_.empty() || r.ec != std::errc() || r.ptr != text_.data() + text_.size()) {
      fail("'" + text_ + "' is not an integer in range");
    }
    return x;
  }
  bool boolean() const {
    if (text_ == "true" || text_ == "1") return true;
    if (text_ == "false" || text_ == "0") return false;
    fail("'" + text_ + "' is not true/false/1/0");
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw TableError(place(source_, line_, column_) + ": " + why);
  }
  const std::string& text_;
  const std::string& source_;
  std::size_t line_;
  const char* column_;
};

// One column of a table: its header name, how a record's field is written, how it is read back.
template <class Record>
struct Column {
  const char* name;
  void (*write)(text::CsvRow& row, const Record& record);
  void (*read)(const Field& field, Record& record);
};

// Booleans as the study has always written them.
int as_digit(bool b) {
  return b ? 1 : 0;
}

using RunColumn = Column<RunRecord>;
using Row = text::CsvRow;

// runs.csv (docs/analysis.md section 5.1), in the order the study writes it.
const RunColumn run_table[] = {
    {"density_label", [](Row& w, const RunRecord& r) { w.text(r.density_label); },
     [](const Field& f, RunRecord& r) { r.density_label = f.non_empty_text(); }},
    {"target_volume_fraction",
     [](Row& w, const RunRecord& r) { w.number(r.target_volume_fraction); },
     [](const Field& f, RunRecord& r) { r.target_volume_fraction = f.optional_number(); }},
    {"volume_fraction", [](Row& w, const RunRecord& r) { w.number(r.volume_fraction); },
     [](const Field& f, RunRecord& r) { r.volume_fraction = f.number(); }},
    {"sample_seed", [](Row& w, const RunRecord& r) { w.number(r.sample_seed); },
     [](const Field& f, RunRecord& r) { r.sample_seed = f.integer<std::uint64_t>(); }},
    {"intruder_x", [](Row& w, const RunRecord& r) { w.number(r.intruder_x); },
     [](const Field& f, RunRecord& r) { r.intruder_x = f.number(); }},
    {"force_over_cohesion", [](Row& w, const RunRecord& r) { w.number(r.force_over_cohesion); },
     [](const Field& f, RunRecord& r) { r.force_over_cohesion = f.number(); }},
    {"depth_weight_fraction", [](Row& w, const RunRecord& r) { w.number(r.depth_weight_fraction); },
     [](const Field& f, RunRecord& r) { r.depth_weight_fraction = f.number(); }},
    {"average_velocity", [](Row& w, const RunRecord& r) { w.number(r.average_velocity); },
     [](const Field& f, RunRecord& r) { r.average_velocity = f.optional_number(); }},
    {"has_plateau", [](Row& w, const RunRecord& r) { w.number(as_digit(r.has_plateau)); },
     [](const Field& f, RunRecord& r) { r.has_plateau = f.boolean(); }},
    {"reached_floor", [](Row& w, const RunRecord& r) { w.number(as_digit(r.reached_floor)); },
     [](const Field& f, RunRecord& r) { r.reached_floor = f.boolean(); }},
    {"bonds_broken", [](Row& w, const RunRecord& r) { w.number(r.bonds_broken); },
     [](const Field& f, RunRecord& r) { r.bonds_broken = f.integer<std::int64_t>(); }},
    {"run_dir", [](Row& w, const RunRecord& r) { w.text(r.run_dir); },
     [](const Field& f, RunRecord& r) { r.run_dir = f.text(); }},
};

using SampleColumn = Column<SampleRecord>;

// samples.csv (docs/analysis.md section 5.2).
const SampleColumn sample_table[] = {
    {"sample_seed", [](Row& w, const SampleRecord& s) { w.number(s.sample_seed); },
     [](const Field& f, SampleRecord& s) { s.sample_seed = f.integer<std::uint64_t>(); }},
    {"volume_fraction_max", [](Row& w, const SampleRecord& s) { w.number(s.volume_fraction_max); },
     [](const Field& f, SampleRecord& s) { s.volume_fraction_max = f.number(); }},
    {"volume_fraction_min", [](Row& w, const SampleRecord& s) { w.number(s.volume_fraction_min); },
     [](const Field& f, SampleRecord& s) { s.volume_fraction_min = f.number(); }},
    {"bond_number", [](Row& w, const SampleRecord& s) { w.number(s.bond_number); },
     [](const Field& f, SampleRecord& s) { s.bond_number = f.number(); }},
};

using PulloutColumn = Column<PulloutRecord>;

// pullout.csv (docs/analysis.md section 5.4).
const PulloutColumn pullout_table[] = {
    {"sample_seed", [](Row& w, const PulloutRecord& r) { w.number(r.sample_seed); },
     [](const Field& f, PulloutRecord& r) { r.sample_seed = f.integer<std::uint64_t>(); }},
    {"density_label", [](Row& w, const PulloutRecord& r) { w.text(r.density_label); },
     [](const Field& f, PulloutRecord& r) { r.density_label = f.non_empty_text(); }},
    {"force_over_cohesion", [](Row& w, const PulloutRecord& r) { w.number(r.force_over_cohesion); },
     [](const Field& f, PulloutRecord& r) { r.force_over_cohesion = f.number(); }},
    {"escaped", [](Row& w, const PulloutRecord& r) { w.number(as_digit(r.escaped)); },
     [](const Field& f, PulloutRecord& r) { r.escaped = f.boolean(); }},
    {"pull_force_over_drive",
     [](Row& w, const PulloutRecord& r) { w.number(r.pull_force_over_drive); },
     [](const Field& f, PulloutRecord& r) { r.pull_force_over_drive = f.number(); }},
    {"pull_force_over_weight",
     [](Row& w, const PulloutRecord& r) { w.number(r.pull_force_over_weight); },
     [](const Field& f, PulloutRecord& r) { r.pull_force_over_weight = f.number(); }},
    {"pull_force_over_cohesion",
     [](Row& w, const PulloutRecord& r) { w.number(r.pull_force_over_cohesion); },
     [](const Field& f, PulloutRecord& r) { r.pull_force_over_cohesion = f.number(); }},
    {"bonds_restored", [](Row& w, const PulloutRecord& r) { w.number(r.bonds_restored); },
     [](const Field& f, PulloutRecord& r) { r.bonds_restored = f.integer<std::int64_t>(); }},
};

using ShearColumn = Column<ShearRecord>;

// shear.csv (docs/analysis.md section 5.4).
const ShearColumn shear_table[] = {
    {"sample_seed", [](Row& w, const ShearRecord& r) { w.number(r.sample_seed); },
     [](const Field& f, ShearRecord& r) { r.sample_seed = f.integer<std::uint64_t>(); }},
    {"state", [](Row& w, const ShearRecord& r) { w.text(r.state); },
     [](const Field& f, ShearRecord& r) {
       r.state = f.non_empty_text();
       if (r.state != "intact" && r.state != "collapsed") f.fail("expected intact or collapsed");
     }},
    {"depth_fraction", [](Row& w, const ShearRecord& r) { w.number(r.depth_fraction); },
     [](const Field& f, ShearRecord& r) { r.depth_fraction = f.number(); }},
    {"depth", [](Row& w, const ShearRecord& r) { w.number(r.depth); },
     [](const Field& f, ShearRecord& r) { r.depth = f.number(); }},
    {"normal_stress", [](Row& w, const ShearRecord& r) { w.number(r.normal_stress); },
     [](const Field& f, ShearRecord& r) { r.normal_stress = f.number(); }},
    {"shear_strength", [](Row& w, const ShearRecord& r) { w.number(r.shear_strength); },
     [](const Field& f, ShearRecord& r) { r.shear_strength = f.number(); }},
    {"failed", [](Row& w, const ShearRecord& r) { w.number(as_digit(r.failed)); },
     [](const Field& f, ShearRecord& r) { r.failed = f.boolean(); }},
    {"bonds_across", [](Row& w, const ShearRecord& r) { w.number(r.bonds_across); },
     [](const Field& f, ShearRecord& r) { r.bonds_across = f.integer<std::int64_t>(); }},
};

using DragColumn = Column<DragRecord>;

// drag.csv (docs/analysis.md section 5.4).
const DragColumn drag_table[] = {
    {"sample_seed", [](Row& w, const DragRecord& r) { w.number(r.sample_seed); },
     [](const Field& f, DragRecord& r) { r.sample_seed = f.integer<std::uint64_t>(); }},
    {"density_label", [](Row& w, const DragRecord& r) { w.text(r.density_label); },
     [](const Field& f, DragRecord& r) { r.density_label = f.non_empty_text(); }},
    {"force_over_cohesion", [](Row& w, const DragRecord& r) { w.number(r.force_over_cohesion); },
     [](const Field& f, DragRecord& r) { r.force_over_cohesion = f.number(); }},
    {"drag", [](Row& w, const DragRecord& r) { w.number(as_digit(r.drag)); },
     [](const Field& f, DragRecord& r) { r.drag = f.boolean(); }},
    {"viscosity", [](Row& w, const DragRecord& r) { w.number(r.viscosity); },
     [](const Field& f, DragRecord& r) { r.viscosity = f.number(); }},
    {"depth_weight_fraction",
     [](Row& w, const DragRecord& r) { w.number(r.depth_weight_fraction); },
     [](const Field& f, DragRecord& r) { r.depth_weight_fraction = f.number(); }},
    {"average_velocity", [](Row& w, const DragRecord& r) { w.number(r.average_velocity); },
     [](const Field& f, DragRecord& r) { r.average_velocity = f.optional_number(); }},
    {"bonds_broken", [](Row& w, const DragRecord& r) { w.number(r.bonds_broken); },
     [](const Field& f, DragRecord& r) { r.bonds_broken = f.integer<std::int64_t>(); }},
};

template <class Record, std::size_t N>
std::vector<std::string> names_of(const Column<Record> (&columns)[N]) {
  std::vector<std::string> names;
  for (const Column<Record>& c : columns)
    names.emplace_back(c.name);
  return names;
}

template <class Record, std::size_t N>
std::string format_record(const Record& record, const Column<Record> (&columns)[N]) {
  Row row;
  for (const Column<Record>& c : columns)
    c.write(row, record);
  return row.line();
}

// A table's records, each with the line it was read from. Columns are found by header name, in
// any order; columns not in `columns` are ignored.
template <class Record, std::size_t N>
std::vector<std::pair<Record, std::size_t>> read_records(std::string_view text,
                                                         const std::string& source,
                                                         const Column<Record> (&columns)[N]) {
  std::vector<text::CsvRecord> rows;
  try {
    rows = text::read_csv(text);
  } catch (const text::CsvSyntaxError& e) {
    throw TableError(source + ":" + std::to_string(e.line) + ": " + e.what());
  }
  if (rows.empty()) throw TableError(source + ": empty table (no header)");
  const text::CsvRecord& header = rows.front();
  const std::string where = source + ":" + std::to_string(header.line);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    if (!index.emplace(header.fields[i], i).second) {
      throw TableError(where + ": column '" + header.fields[i] + "' appears twice");
    }
  }
  std::array<std::size_t, N> at{};
  for (std::size_t k = 0; k < N; ++k) {
    const auto it = index.find(columns[k].name);
    if (it == index.end()) {
      throw TableError(where + ": missing column '" + columns[k].name + "'");
    }
    at[k] = it->second;
  }
  std::vector<std::pair<Record, std::size_t>> records;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const text::CsvRecord& row = rows[i];
    if (row.fields.size() != header.fields.size()) {
      throw TableError(source + ":" + std::to_string(row.line) + ": " +
                       std::to_string(row.fields.size()) + " fields, the header has " +
                       std::to_string(header.fields.size()));
    }
    Record record;
    for (std::size_t k = 0; k < N; ++k)
      columns[k].read(Field(row.fields[at[k]], source, row.line, columns[k].name), record);
    records.emplace_back(std::move(record), row.line);
  }
  return records;
}

std::string read_table_file(const std::filesystem::path& path) {
  try {
    return text::read_file(path);
  } catch (const std::runtime_error& e) {
    throw TableError(e.what());
  }
}

}  // namespace

const std::vector<std::string>& run_columns() {
  static const std::vector<std::string> names = names_of(run_table);
  return names;
}

const std::vector<std::string>& sample_columns() {
  static const std::vector<std::string> names = names_of(sample_table);
  return names;
}

std::string runs_csv_header() {
  return text::csv_header(run_columns());
}

std::string format_run_row(const RunRecord& record) {
  return format_record(record, run_table);
}

std::string samples_csv_header() {
  return text::csv_header(sample_columns());
}

std::string format_sample_row(const SampleRecord& record) {
  return format_record(record, sample_table);
}

std::string pullout_csv_header() {
  return text::csv_header(names_of(pullout_table));
}

std::string format_pullout_row(const PulloutRecord& record) {
  return format_record(record, pullout_table);
}

std::string shear_csv_header() {
  return text::csv_header(names_of(shear_table));
}

std::string format_shear_row(const ShearRecord& record) {
  return format_record(record, shear_table);
}

std::string drag_csv_header() {
  return text::csv_header(names_of(drag_table));
}

std::string format_drag_row(const DragRecord& record) {
  return format_record(record, drag_table);
}

namespace {

template <class Record, std::size_t N>
std::vector<Record> plain_records(std::string_view text, const std::string& source,
                                  const Column<Record> (&columns)[N]) {
  std::vector<Record> out;
  for (auto& [record, line] : read_records(text, source, columns))
    out.push_back(std::move(record));
  return out;
}

}  // namespace

std::vector<PulloutRecord> parse_pullout_csv(std::string_view text, const std::string& source) {
  return plain_records(text, source, pullout_table);
}

std::vector<ShearRecord> parse_shear_csv(std::string_view text, const std::string& source) {
  return plain_records(text, source, shear_table);
}

std::vector<DragRecord> parse_drag_csv(std::string_view text, const std::string& source) {
  return plain_records(text, source, drag_table);
}

std::vector<PulloutRecord> read_pullout_csv(const std::filesystem::path& path) {
  return parse_pullout_csv(read_table_file(path), path.string());
}

std::vector<ShearRecord> read_shear_csv(const std::filesystem::path& path) {
  return parse_shear_csv(read_table_file(path), path.string());
}

std::vector<DragRecord> read_drag_csv(const std::filesystem::path& path) {
  return parse_drag_csv(read_table_file(path), path.string());
}

std::vector<RunRecord> parse_runs_csv(std::string_view text, const std::string& source) {
  std::vector<RunRecord> runs;
  for (auto& [record, line] : read_records(text, source, run_table)) {
    if (record.has_plateau && !record.average_velocity) {
      throw TableError(place(source, line, "average_velocity") +
                       ": empty, but has_plateau is true");
    }
    runs.push_back(std::move(record));
  }
  return runs;
}

std::vector<SampleRecord> parse_samples_csv(std::string_view text, const std::string& source) {
  std::vector<SampleRecord> samples;
  std::set<std::uint64_t> seen;
  for (const auto& [record, line] : read_records(text, source, sample_table)) {
    if (!seen.insert(record.sample_seed).second) {
      throw TableError(place(source, line, "sample_seed") + ": seed " +
                       std::to_string(record.sample_seed) + " appears twice");
    }
    samples.push_back(record);
  }
  return samples;
}

std::vector<RunRecord> read_runs_csv(const std::filesystem::path& path) {
  return parse_runs_csv(read_table_file(path), path.string());
}

std::vector<SampleRecord> read_samples_csv(const std::filesystem::path& path) {
  return parse_samples_csv(read_table_file(path), path.string());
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
