#include "src/io/csv.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <map>
#include <sstream>

#include "src/core/errors.hpp"
#include "src/io/number.hpp"

namespace pumpsim {

int CsvTable::index(std::string_view column_name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i].text == column_name) return static_cast<int>(i);
  return -1;
}

namespace {

// Length of the line end at `pos` ("\r\n", "\n" or a lone "\r"), 0 when there is none.
size_t line_end_length(std::string_view text, size_t pos) {
  if (pos >= text.size()) return 0;
  if (text[pos] == '\n') return 1;
  if (text[pos] != '\r') return 0;
  return pos + 1 < text.size() && text[pos + 1] == '\n' ? 2 : 1;
}

// Splits one logical record starting at `pos`; advances `pos` and `line` past it. A quoted field
// may span lines; columns count from the start of the line they are on.
std::vector<CsvField> split_record(std::string_view text, size_t& pos, int& line,
                                   const std::string& file) {
  std::vector<CsvField> fields;
  size_t line_start = pos;
  const auto column_at = [&](size_t at) { return static_cast<int>(at - line_start) + 1; };
  CsvField field;
  field.column = 1;
  field.line = line;
  bool quoted = false, was_quoted = false;
  int quote_line = 0, quote_column = 0;
  while (pos < text.size()) {
    const char c = text[pos];
    if (quoted) {
      if (c == '"') {
        if (pos + 1 < text.size() && text[pos + 1] == '"') {
          field.text += '"';
          pos += 2;
          continue;
        }
        quoted = false;
        ++pos;
        continue;
      }
      if (const size_t end = line_end_length(text, pos)) {  // a line break inside the quotes
        field.text += text.substr(pos, end);
        pos += end;
        ++line;
        line_start = pos;
        continue;
      }
      field.text += c;
      ++pos;
      continue;
    }
    if (c == '"') {
      if (!trim(field.text).empty() || was_quoted)
        throw InputError(file, line, column_at(pos),
                         "unexpected '\"' inside an unquoted field (quote the whole field)");
      field.text.clear();
      quoted = was_quoted = true;
      quote_line = line;
      quote_column = column_at(pos);
      ++pos;
      continue;
    }
    if (c == ',') {
      fields.push_back(field);
      field = CsvField{};
      field.column = column_at(pos) + 1;
      field.line = line;
      was_quoted = false;
      ++pos;
      continue;
    }
    if (c == '\n' || c == '\r') break;
    if (was_quoted && c != ' ' && c != '\t')
      throw InputError(file, line, column_at(pos),
                       "text after a closing quote (expected ',' or the end of the line)");
    field.text += c;
    ++pos;
  }
  if (quoted)
    throw InputError(file, quote_line, quote_column,
                     "the quoted field starting here is not closed before the end of the file");
  if (!was_quoted) field.text = std::string(trim(field.text));
  fields.push_back(field);
  for (auto& f : fields) f.text = std::string(trim(f.text));
  pos += line_end_length(text, pos);
  ++line;
  return fields;
}

}  // namespace

CsvTable parse_csv(std::string_view text, const std::string& file) {
  CsvTable table;
  table.file = file;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);  // UTF-8 byte order mark
  if (text.find('\0') != std::string_view::npos)
    throw InputError(file, 0, 0, "the file holds a NUL byte: not a text CSV file");
  size_t pos = 0;
  int line = 1;
  bool have_header = false;
  while (pos < text.size()) {
    // comments and blank lines
    const size_t eol = std::min(text.find_first_of("\r\n", pos), text.size());
    const std::string_view stripped = trim(text.substr(pos, eol - pos));
    if (stripped.empty() || stripped.front() == '#') {
      pos = eol + line_end_length(text, eol);
      ++line;
      continue;
    }
    const int record_line = line;
    auto fields = split_record(text, pos, line, file);
    if (!have_header) {
      if (fields.size() == 1 && fields.front().text.find(';') != std::string::npos)
        throw InputError(file, record_line, 0,
                         "the header holds ';' and no ',': a ';'-separated table (a spreadsheet's export with a "
                         "decimal comma?); pumpsim reads ','-separated CSV with '.' as the decimal mark");
      table.header = std::move(fields);
      table.header_line = record_line;
      have_header = true;
      continue;
    }
    if (fields.size() != table.header.size())
      throw InputError(file, record_line, 0,
                       fmt::format("expected {} fields as in the header (line {}), found {}{}",
                                   table.header.size(), table.header_line, fields.size(),
                                   fields.size() > table.header.size()
                                       ? " (a decimal comma, e.g. 0,5? pumpsim reads '.' as the decimal mark and "
                                         "',' as the separator)"
                                       : ""));
    table.rows.push_back(CsvRow{record_line, std::move(fields)});
  }
  if (!have_header) throw InputError(file, 0, 0, "the file is empty (expected a header line)");
  return table;
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_csv(buffer.str(), path);
}

std::optional<double> CheckedTable::number(const CsvRow& row, std::string_view column) const {
  const int i = table_.index(column);
  if (i < 0 || row.fields[i].text.empty()) return std::nullopt;
  return parse_number(row.fields[i].text);
}

double CheckedTable::required_number(const CsvRow& row, std::string_view column) const {
  const auto value = number(row, column);
  if (!value)
    throw InputError(table_.file, row.line, 0, fmt::format("column '{}' has no value", column));
  return *value;
}

std::string CheckedTable::text(const CsvRow& row, std::string_view column) const {
  const int i = table_.index(column);
  return i < 0 ? std::string() : row.fields[i].text;
}

static std::string describe_range(const ColumnSpec& spec) {
  const bool has_min = spec.min > -std::numeric_limits<double>::infinity();
  const bool has_max = spec.max < std::numeric_limits<double>::infinity();
  const std::string lo = fmt::format("{} {}", spec.min_exclusive ? ">" : ">=", spec.min);
  if (has_min && has_max) return fmt::format("a number {} and <= {}", lo, spec.max);
  if (has_min) return fmt::format("a number {}", lo);
  if (has_max) return fmt::format("a number <= {}", spec.max);
  return "a number";
}

CheckedTable check_table(CsvTable table, const TableSchema& schema) {
  constexpr size_t kMaxDiagnostics = 25;
  std::vector<Diagnostic> errors;
  const auto add = [&](int line, int column, std::string message) {
    if (errors.size() < kMaxDiagnostics) errors.push_back({table.file, line, column, std::move(message)});
  };
  const auto find_spec = [&](const std::string& name) -> const ColumnSpec* {
    for (const auto& c : schema.columns)
      if (c.name == name) return &c;
    return nullptr;
  };

  // Header: duplicates, missing required, unknown.
  std::vector<std::string> extra;
  for (size_t i = 0; i < table.header.size(); ++i) {
    const auto& h = table.header[i];
    if (h.text.empty()) add(h.line, h.column, "empty column name in the header");
    for (size_t j = 0; j < i; ++j)
      if (table.header[j].text == h.text)
        add(h.line, h.column, fmt::format("column '{}' appears twice", h.text));
    if (!h.text.empty() && !find_spec(h.text)) {
      if (schema.extra_numeric_columns)
        extra.push_back(h.text);
      else {
        std::vector<std::string> known;
        for (const auto& c : schema.columns) known.push_back(c.name);
        add(h.line, h.column,
            fmt::format("unknown column '{}' in a {}; expected columns: {}", h.text, schema.what,
                        fmt::join(known, ", ")));
      }
    }
  }
  for (const auto& spec : schema.columns)
    if (spec.required && table.index(spec.name) < 0)
      add(table.header_line, 0,
          fmt::format("missing required column '{}'{}", spec.name,
                      spec.meaning.empty() ? "" : fmt::format(" ({})", spec.meaning)));
  if (table.rows.empty()) add(0, 0, fmt::format("no data rows: a {} needs at least one", schema.what));
  if (!errors.empty()) throw InputError(errors);

  // Unknown columns none of whose cells is a number are text columns (groupings), when allowed.
  std::vector<std::string> extra_text;
  std::map<std::string, int> numbers_in;  // unknown column -> its numeric cells
  if (schema.extra_text_columns) {
    for (const auto& name : extra) {
      const int i = table.index(name);
      int numbers = 0, texts = 0;
      for (const auto& row : table.rows) {
        const auto& cell = row.fields[static_cast<size_t>(i)].text;
        if (cell.empty()) continue;
        (parse_number(cell) ? numbers : texts) += 1;
      }
      numbers_in[name] = numbers;
      if (numbers == 0 && texts > 0) extra_text.push_back(name);
    }
    extra.erase(std::remove_if(extra.begin(), extra.end(),
                               [&](const std::string& n) {
                                 return std::find(extra_text.begin(), extra_text.end(), n) != extra_text.end();
                               }),
                extra.end());
  }
  const auto is_text_column = [&](const std::string& name) {
    return std::find(extra_text.begin(), extra_text.end(), name) != extra_text.end();
  };

  // Cells.
  for (const auto& row : table.rows) {
    for (size_t i = 0; i < table.header.size(); ++i) {
      const auto& name = table.header[i].text;
      const auto& cell = row.fields[i];
      const ColumnSpec* spec = find_spec(name);
      if (!spec) {  // a covariate: numeric or blank (or a text column, checked above)
        if (is_text_column(name)) continue;
        if (!cell.text.empty() && !parse_number(cell.text))
          add(cell.line, cell.column,
              schema.extra_text_columns
                  ? fmt::format("column '{}' is not in the {} schema and mixes numbers ({} cells) with text; "
                                "expected a number in every cell (a numeric covariate) or text in every cell "
                                "(a grouping), got '{}'",
                                name, schema.what, numbers_in[name], cell.text)
                  : fmt::format("column '{}' is not in the {} schema, so it is read as a numeric "
                                "covariate; expected a number or a blank cell, got '{}'",
                                name, schema.what, cell.text));
        continue;
      }
      if (cell.text.empty()) {
        if (!spec->blank_ok)
          add(cell.line, cell.column,
              fmt::format("column '{}' is blank; expected {}", name,
                          spec->type == ColumnType::Number ? describe_range(*spec)
                                                           : std::string("a value")));
        continue;
      }
      if (spec->type == ColumnType::Number) {
        const auto value = parse_number(cell.text);
        const bool low = value && (spec->min_exclusive ? *value <= spec->min : *value < spec->min);
        const bool high = value && *value > spec->max;
        if (!value || low || high)
          add(cell.line, cell.column,
              fmt::format("column '{}'{}: expected {}, got '{}'{}", name,
                          spec->meaning.empty() ? "" : fmt::format(" ({})", spec->meaning),
                          describe_range(*spec), cell.text,
                          !value && cell.text.find(',') != std::string::npos
                              ? " (a decimal comma? pumpsim reads '.' as the decimal mark)"
                              : ""));
      } else if (spec->type == ColumnType::Choice) {
        if (std::find(spec->choices.begin(), spec->choices.end(), cell.text) == spec->choices.end())
          add(cell.line, cell.column,
              fmt::format("column '{}': expected one of {}, got '{}'", name,
                          fmt::join(spec->choices, ", "), cell.text));
      }
    }
  }
  // Duplicate keys.
  if (!schema.key_columns.empty()) {
    std::map<std::string, int> seen;
    for (const auto& row : table.rows) {
      std::string key;
      for (const auto& k : schema.key_columns) {
        const int i = table.index(k);
        key += (i >= 0 ? row.fields[i].text : std::string()) + "\x1f";
      }
      const auto [it, inserted] = seen.emplace(key, row.line);
      if (!inserted) {
        std::string shown;
        for (const auto& k : schema.key_columns) {
          const int i = table.index(k);
          shown += fmt::format("{}{}={}", shown.empty() ? "" : ", ", k, i >= 0 ? row.fields[i].text : "");
        }
        const int i0 = table.index(schema.key_columns.front());
        add(i0 >= 0 ? row.fields[i0].line : row.line, i0 >= 0 ? row.fields[i0].column : 0,
            fmt::format("duplicate id ({}): already used on line {}", shown, it->second));
      }
    }
  }
  if (!errors.empty()) throw InputError(errors);
  CheckedTable checked;
  checked.table_ = std::move(table);
  checked.extra_ = std::move(extra);
  checked.extra_text_ = std::move(extra_text);
  return checked;
}

ColumnSpec number_column(std::string name, std::string meaning, double min, bool min_exclusive,
                         double max) {
  ColumnSpec c;
  c.name = std::move(name);
  c.meaning = std::move(meaning);
  c.min = min;
  c.min_exclusive = min_exclusive;
  c.max = max;
  return c;
}

ColumnSpec text_column(std::string name, bool required) {
  ColumnSpec c;
  c.name = std::move(name);
  c.type = ColumnType::Text;
  c.required = required;
  c.blank_ok = !required;
  return c;
}

ColumnSpec choice_column(std::string name, std::vector<std::string> choices) {
  ColumnSpec c;
  c.name = std::move(name);
  c.type = ColumnType::Choice;
  c.choices = std::move(choices);
  return c;
}

ColumnSpec optional_column(ColumnSpec column) {
  column.required = false;
  column.blank_ok = true;
  return column;
}

CheckedTable load_table(const std::string& path, const TableSchema& schema) {
  return check_table(read_csv(path), schema);
}

}  // namespace pumpsim
