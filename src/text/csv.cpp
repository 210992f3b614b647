#include "text/csv.h"

namespace qs::text {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<CsvRecord> read_csv(std::string_view text) {
  std::vector<CsvRecord> rows;
  CsvRecord row{{std::string()}, 1};
  bool quoted = false;
  bool blank = true;  // nothing but spaces and tabs so far in this row
  std::size_t line = 1;
  const auto end_row = [&] {
    if (!blank) rows.push_back(std::move(row));
    row = CsvRecord{{std::string()}, line};
    blank = true;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        row.fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        row.fields.back() += c;
      }
    } else if (c == '\n' || (c == '\r' && (i + 1 == text.size() || text[i + 1] == '\n'))) {
      if (c == '\r' && i + 1 < text.size()) ++i;
      ++line;
      end_row();
    } else if (c == '"') {
      quoted = true;
      blank = false;
    } else if (c == ',') {
      row.fields.emplace_back();
      blank = false;
    } else {
      if (c != ' ' && c != '\t') blank = false;
      row.fields.back() += c;
    }
  }
  if (quoted) throw CsvSyntaxError(row.line);
  end_row();
  return rows;
}

void CsvRow::separate() {
  if (!first_) line_ += ',';
  first_ = false;
}

CsvRow& CsvRow::text(std::string_view field) {
  separate();
  line_ += csv_field(field);
  return *this;
}

CsvRow& CsvRow::number(const std::optional<double>& x) {
  separate();
  if (x) append_number(line_, *x);
  return *this;
}

std::string csv_header(const std::vector<std::string>& columns) {
  CsvRow row;
  for (const std::string& c : columns)
    row.text(c);
  return row.line();
}

}  // namespace qs::text
