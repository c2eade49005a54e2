// CSV reading with schema checks. Every problem is reported with file, line and column and what
// was expected; a table that fails any check is rejected whole (InputError).
//
// Format: RFC 4180 fields (double quotes for commas), first non-comment line is the header,
// lines starting with '#' are comments (used for notes on assumptions), blank lines are skipped.
// A line ends at "\n", "\r\n" or a lone "\r".
#pragma once
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace pumpsim {

struct CsvField {
  std::string text;
  int column = 0;  // 1-based character column where the field starts
  int line = 0;    // 1-based line where it starts (a quoted field before it may span lines)
};

struct CsvRow {
  int line = 0;
  std::vector<CsvField> fields;
};

struct CsvTable {
  std::string file;
  int header_line = 0;
  std::vector<CsvField> header;
  std::vector<CsvRow> rows;
  int index(std::string_view column_name) const;  // -1 when absent
};

// Bounds of an input table, each refused with its name (InputError). Assumptions (not from the
// paper): ten times the largest table the tools are meant for (the 100,000-row diagnose benchmark
// is 12 MB), so that a wrong file (a disk image, /dev/zero) is refused before it fills the memory.
struct CsvLimits {
  std::size_t max_bytes = std::size_t(256) << 20;        // 256 MiB
  std::size_t max_rows = 2'000'000;
  std::size_t max_columns = 100'000;
  std::size_t max_line_bytes = std::size_t(8) << 20;     // 8 MiB (100,000 column names fit)
};
inline constexpr CsvLimits kCsvLimits{};

// Parses CSV text; `file` names it in messages. Text must be UTF-8. Throws InputError.
CsvTable parse_csv(std::string_view text, const std::string& file, const CsvLimits& limits = kCsvLimits);
// Reads and parses a file. Throws InputError (also when it cannot be opened, is not a regular
// file (a device, a FIFO, a folder) or is larger than limits.max_bytes).
CsvTable read_csv(const std::string& path, const CsvLimits& limits = kCsvLimits);

// Reads a whole input file (a table, a model, a summary) after checking it is a regular file of at
// most max_bytes; InputError naming the file and the limit otherwise.
std::string read_input_file(const std::string& path, std::size_t max_bytes = kCsvLimits.max_bytes);

// The first byte offset at which `text` is not valid UTF-8, or npos.
std::size_t invalid_utf8_at(std::string_view text);

enum class ColumnType { Number, Text, Choice };

struct ColumnSpec {
  std::string name;
  ColumnType type = ColumnType::Number;
  bool required = true;  // the column must be present
  bool blank_ok = false; // a present column may have blank cells (value absent)
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;  // value must be > min (e.g. a diameter)
  std::vector<std::string> choices;  // for ColumnType::Choice
  std::string meaning;  // "plastic viscosity of the bulk, Pa.s", used in messages
};

// Builders of the columns of a TableSchema.
// A number column: value >= min (> min when min_exclusive), <= max.
ColumnSpec number_column(std::string name, std::string meaning,
                         double min = -std::numeric_limits<double>::infinity(),
                         bool min_exclusive = false,
                         double max = std::numeric_limits<double>::infinity());
// A text column; one that is not required may also have blank cells.
ColumnSpec text_column(std::string name, bool required = true);
// A text column whose cells must be one of `choices`.
ColumnSpec choice_column(std::string name, std::vector<std::string> choices);
// The same column, but it may be absent, and its cells blank.
ColumnSpec optional_column(ColumnSpec column);

struct TableSchema {
  std::string what;  // "measurement table"
  std::vector<ColumnSpec> columns;
  std::vector<std::string> key_columns;  // together unique per row
  bool extra_numeric_columns = false;    // keep unknown numeric columns (covariates)
  // With extra_numeric_columns: an unknown column none of whose cells is a number is kept as a
  // text column (a grouping); a column mixing numbers and text is still refused.
  bool extra_text_columns = false;
};

// A table that passed its schema; typed access by column name.
class CheckedTable {
 public:
  const CsvTable& raw() const { return table_; }
  const std::vector<CsvRow>& rows() const { return table_.rows; }
  const std::string& file() const { return table_.file; }
  bool has_column(std::string_view name) const { return index(name) >= 0; }
  int index(std::string_view name) const;  // -1 when absent; constant time (a table may have 100k columns)
  // Value of a number column; nullopt when the column is absent or the cell blank.
  std::optional<double> number(const CsvRow& row, std::string_view column) const;
  double required_number(const CsvRow& row, std::string_view column) const;
  std::string text(const CsvRow& row, std::string_view column) const;  // "" when absent
  // Where a cell of the row stands in the file, for an InputError: its column (1-based); 0 when the
  // column is absent.
  int column_of(const CsvRow& row, std::string_view column) const;
  // Unknown numeric columns kept as covariates (when the schema allows them).
  const std::vector<std::string>& extra_columns() const { return extra_; }
  const std::vector<int>& extra_indices() const { return extra_index_; }  // their columns, in the same order
  // Unknown text columns kept as groupings (when the schema allows them).
  const std::vector<std::string>& extra_text_columns() const { return extra_text_; }
  const std::vector<int>& extra_text_indices() const { return extra_text_index_; }  // in the same order

 private:
  friend CheckedTable check_table(CsvTable table, const TableSchema& schema);
  CsvTable table_;
  std::vector<std::string> extra_;
  std::vector<int> extra_index_;
  std::vector<std::string> extra_text_;
  std::vector<int> extra_text_index_;
  std::unordered_map<std::string, int> index_;
};

// Checks a parsed table against a schema: required and unknown columns, duplicate headers, cell
// types and ranges, duplicate keys, no data rows. Reports every problem found (up to a limit).
CheckedTable check_table(CsvTable table, const TableSchema& schema);

// read_csv + check_table.
CheckedTable load_table(const std::string& path, const TableSchema& schema);

}  // namespace pumpsim
