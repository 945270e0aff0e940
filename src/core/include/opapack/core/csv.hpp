#pragma once
/// @file
/// A small RFC 4180 CSV reader whose every error names the file, line, column and value.

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace opapack {

/// The header of a table: its source name and column positions, shared by its rows.
struct CsvLayout {
  std::string source;
  std::vector<std::string> header;
  std::map<std::string, int> columns;
  int column_index(const std::string& name) const {
    const auto it = columns.find(name);
    return it == columns.end() ? -1 : it->second;
  }
};

/// One data row of a CSV table, with typed accessors that throw Error(kInput) naming
/// "<file>:<line>: column '<name>'" and the bad value.
class CsvRow {
 public:
  CsvRow(std::shared_ptr<const CsvLayout> layout, std::vector<std::string> cells, std::size_t line)
      : layout_(std::move(layout)), cells_(std::move(cells)), line_(line) {}

  /// 1-based line number in the file.
  std::size_t line() const { return line_; }
  /// "<file>:<line>", for messages.
  std::string where() const;
  /// True when the table has the column and this row's cell is not empty.
  bool has(const std::string& column) const;
  /// The raw text of a cell. @throws Error(kInput) when the table has no such column.
  const std::string& text(const std::string& column) const;
  /// The cell, or `fallback` when the column is absent or the cell empty.
  std::string text_or(const std::string& column, const std::string& fallback) const;
  /// A required non-empty cell. @throws Error(kInput) when missing or empty.
  const std::string& required(const std::string& column) const;
  /// @throws Error(kInput) when the cell is not a finite number.
  double number(const std::string& column) const;
  /// @throws Error(kInput) when the cell is not an integer in [lo, hi].
  long integer(const std::string& column, long lo, long hi) const;
  /// Accepts 0/1, true/false, yes/no. @throws Error(kInput) otherwise.
  bool boolean(const std::string& column) const;

 private:
  [[noreturn]] void fail(const std::string& column, const std::string& what) const;
  std::shared_ptr<const CsvLayout> layout_;
  std::vector<std::string> cells_;
  std::size_t line_;
};

class CsvTable {
 public:
  /// Reads a file with a header line. @throws Error(kInput) when the file cannot be read, a
  /// quote is unterminated, a row has a different number of cells than the header, or a header
  /// name repeats.
  static CsvTable read_file(const std::string& path);
  /// Parses text; `source` names it in errors.
  static CsvTable parse(const std::string& text, const std::string& source);

  const std::string& source() const { return layout_->source; }
  const std::vector<std::string>& header() const { return layout_->header; }
  const std::vector<CsvRow>& rows() const { return rows_; }
  bool has_column(const std::string& name) const { return layout_->column_index(name) >= 0; }
  /// @throws Error(kInput) naming the file and every missing column.
  void require_columns(const std::vector<std::string>& names) const;

 private:
  std::shared_ptr<const CsvLayout> layout_;
  std::vector<CsvRow> rows_;
};

/// Quotes a field for writing when it holds a comma, quote or newline.
std::string csv_escape(const std::string& field);

}  // namespace opapack
