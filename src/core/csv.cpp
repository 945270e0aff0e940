#include "opapack/core/csv.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "opapack/core/error.hpp"
#include "opapack/core/text.hpp"

namespace opapack {
namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// Splits CSV text into records; each record keeps the line it started on.
std::vector<std::pair<std::vector<std::string>, std::size_t>> split_records(const std::string& text,
                                                                           const std::string& source) {
  std::vector<std::pair<std::vector<std::string>, std::size_t>> records;
  std::vector<std::string> fields;
  std::string field;
  bool in_quotes = false, field_started = false, any = false;
  std::size_t line = 1, record_line = 1, quote_line = 1;
  auto end_field = [&] {
    fields.push_back(field);
    field.clear();
    field_started = false;
  };
  auto end_record = [&] {
    end_field();
    const bool blank = fields.size() == 1 && trim(fields[0]).empty();
    if (!blank) records.emplace_back(std::move(fields), record_line);
    fields.clear();
    any = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (!any) {
      record_line = line;
      any = true;
    }
    if (c == '"' && !field_started) {
      in_quotes = true;
      field_started = true;
      quote_line = line;
    } else if (c == ',') {
      end_field();
    } else if (c == '\n') {
      end_record();
      ++line;
    } else if (c == '\r') {
      // CRLF line ends: the '\n' closes the record.
    } else {
      field += c;
      field_started = true;
    }
  }
  if (in_quotes) throw_input(source + ":" + std::to_string(quote_line), "unterminated quoted field");
  if (any) end_record();
  return records;
}

}  // namespace

std::string CsvRow::where() const { return layout_->source + ":" + std::to_string(line_); }

bool CsvRow::has(const std::string& column) const {
  const int index = layout_->column_index(column);
  return index >= 0 && !trim(cells_[static_cast<std::size_t>(index)]).empty();
}

const std::string& CsvRow::text(const std::string& column) const {
  const int index = layout_->column_index(column);
  if (index < 0) throw_input(layout_->source, "missing column '" + column + "'");
  return cells_[static_cast<std::size_t>(index)];
}

std::string CsvRow::text_or(const std::string& column, const std::string& fallback) const {
  return has(column) ? trim(text(column)) : fallback;
}

const std::string& CsvRow::required(const std::string& column) const {
  const std::string& value = text(column);
  if (trim(value).empty()) fail(column, "is empty");
  return value;
}

void CsvRow::fail(const std::string& column, const std::string& what) const {
  throw_input(where(), "column '" + column + "' " + what);
}

double CsvRow::number(const std::string& column) const {
  const std::string value = trim(required(column));
  double parsed = 0;
  const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), parsed);
  if (ec != std::errc() || ptr != value.data() + value.size() || !std::isfinite(parsed)) {
    fail(column, "value '" + value + "' is not a finite number");
  }
  return parsed;
}

long CsvRow::integer(const std::string& column, long lo, long hi) const {
  const std::string value = trim(required(column));
  long parsed = 0;
  const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), parsed);
  if (ec != std::errc() || ptr != value.data() + value.size()) {
    fail(column, "value '" + value + "' is not an integer");
  }
  if (parsed < lo || parsed > hi) {
    fail(column, "value '" + value + "' is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return parsed;
}

bool CsvRow::boolean(const std::string& column) const {
  const std::string value = ascii_lower(trim(required(column)));
  if (value == "1" || value == "true" || value == "yes") return true;
  if (value == "0" || value == "false" || value == "no") return false;
  fail(column, "value '" + value + "' is not a boolean (0/1, true/false, yes/no)");
}

CsvTable CsvTable::read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input(path, "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

CsvTable CsvTable::parse(const std::string& text, const std::string& source) {
  auto layout = std::make_shared<CsvLayout>();
  layout->source = source;
  // Spreadsheets save UTF-8 with a byte-order mark, which would become part of the first name.
  const std::string_view bom = "\xEF\xBB\xBF";
  auto records = split_records(text.compare(0, bom.size(), bom) == 0 ? text.substr(bom.size()) : text, source);
  if (records.empty()) throw_input(source, "empty CSV file (no header line)");
  for (const auto& name : records.front().first) layout->header.push_back(trim(name));
  for (std::size_t i = 0; i < layout->header.size(); ++i) {
    const std::string& name = layout->header[i];
    if (name.empty()) throw_input(source + ":1", "header column " + std::to_string(i + 1) + " has no name");
    if (!layout->columns.emplace(name, static_cast<int>(i)).second) {
      throw_input(source + ":1", "header column '" + name + "' appears twice");
    }
  }
  CsvTable table;
  table.layout_ = layout;
  for (std::size_t r = 1; r < records.size(); ++r) {
    auto& [cells, line] = records[r];
    if (cells.size() != layout->header.size()) {
      throw_input(source + ":" + std::to_string(line),
                  "row has " + std::to_string(cells.size()) + " cells, the header has " +
                      std::to_string(layout->header.size()));
    }
    table.rows_.emplace_back(layout, std::move(cells), line);
  }
  return table;
}

void CsvTable::require_columns(const std::vector<std::string>& names) const {
  std::string missing;
  for (const auto& name : names) {
    if (!has_column(name)) missing += (missing.empty() ? "'" : ", '") + name + "'";
  }
  if (!missing.empty()) throw_input(source(), "missing column(s) " + missing);
}

std::string csv_escape(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace opapack
