// The one CSV rule of every table the project writes and reads (RFC 4180): fields are separated by
// commas and rows end in "\n"; a field that holds a comma, a double quote or a line break is
// written in double quotes, each quote in it doubled, and every other field as it is. Numbers are
// written by text/numbers.h, in the shortest form that reads back to the same bits.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "text/numbers.h"

namespace qs::text {

// `text` as one field.
std::string csv_field(std::string_view text);

// One row read back: its fields, unquoted, and the 1-based line on which it starts.
struct CsvRecord {
  std::vector<std::string> fields;
  std::size_t line = 0;
};

// A quote that is never closed; `line` is where its row starts.
class CsvSyntaxError : public std::runtime_error {
 public:
  explicit CsvSyntaxError(std::size_t row_line)
      : std::runtime_error("unterminated quote"), line(row_line) {}
  std::size_t line;
};

// Every row of a whole table, by the rule above: a quoted field may hold line breaks; "\r\n" ends
// a row as "\n" does; a line of blanks only is skipped. Throws CsvSyntaxError.
std::vector<CsvRecord> read_csv(std::string_view text);

// One row of a table, built field by field.
class CsvRow {
 public:
  CsvRow& text(std::string_view field);
  // Integers as they are, doubles by append_number ("nan", "inf" for non-finite values).
  template <class Number>
  CsvRow& number(Number x) {
    separate();
    append_number(line_, x);
    return *this;
  }
  CsvRow& number(bool) = delete;  // a table writes its booleans as it documents them
  // An empty field for a missing value.
  CsvRow& number(const std::optional<double>& x);
  // The row with its line break.
  std::string line() const { return line_ + "\n"; }

 private:
  void separate();
  std::string line_;
  bool first_ = true;
};

// A header row: the column names, in order.
std::string csv_header(const std::vector<std::string>& columns);

}  // namespace qs::text
