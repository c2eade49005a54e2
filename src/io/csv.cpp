#include "src/io/csv.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <map>
#include <sys/stat.h>
#include <unistd.h>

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

std::size_t invalid_utf8_at(std::string_view text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte (overlongs and surrogates excluded)
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c == 0xE0) { len = 3; lo = 0xA0; }
    else if (c == 0xED) { len = 3; hi = 0x9F; }
    else if (c >= 0xE1 && c <= 0xEF) len = 3;  // E1-EC and EE-EF (ED is above)
    else if (c == 0xF0) { len = 4; lo = 0x90; }
    else if (c >= 0xF1 && c <= 0xF3) len = 4;
    else if (c == 0xF4) { len = 4; hi = 0x8F; }
    else return i;
    if (i + len > n || p[i + 1] < lo || p[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (p[i + k] < 0x80 || p[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string_view::npos;
}

std::string read_input_file(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO without a writer must not hang; it is refused below anyway.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) throw InputError(path, 0, 0, fmt::format("cannot open the file for reading: {}", std::strerror(errno)));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path, 0, 0, fmt::format("cannot read the file: {}", std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw InputError(path, 0, 0, fmt::format("not a regular file ({}): an input must be a file on disk",
                                             S_ISDIR(st.st_mode)    ? "a folder"
                                             : S_ISFIFO(st.st_mode) ? "a FIFO"
                                             : S_ISCHR(st.st_mode)  ? "a character device"
                                             : S_ISBLK(st.st_mode)  ? "a block device"
                                             : S_ISSOCK(st.st_mode) ? "a socket"
                                                                    : "not a file"));
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    throw InputError(path, 0, 0, fmt::format("the file has {} bytes; the limit for an input file is {} bytes ({} MiB)",
                                             st.st_size, max_bytes, max_bytes >> 20));
  std::string data;
  data.resize(static_cast<std::size_t>(st.st_size));
  std::size_t at = 0;
  for (;;) {
    if (at == data.size()) {
      if (data.size() >= max_bytes + 1) break;
      data.resize(std::min(max_bytes + 1, data.size() + 65536));  // the file grew since fstat
    }
    const ssize_t n = ::read(fd, data.data() + at, data.size() - at);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, 0, 0, fmt::format("cannot read the file: {}", std::strerror(errno)));
    }
    if (n == 0) break;
    at += static_cast<std::size_t>(n);
  }
  data.resize(at);
  if (at > max_bytes)
    throw InputError(path, 0, 0, fmt::format("the file has more than {} bytes, the limit for an input file ({} MiB)",
                                             max_bytes, max_bytes >> 20));
  return data;
}

CsvTable parse_csv(std::string_view text, const std::string& file, const CsvLimits& limits) {
  CsvTable table;
  table.file = file;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);  // UTF-8 byte order mark
  if (text.find('\0') != std::string_view::npos)
    throw InputError(file, 0, 0, "the file holds a NUL byte: not a text CSV file");
  if (text.size() > limits.max_bytes)
    throw InputError(file, 0, 0, fmt::format("the table has {} bytes; the limit is {} bytes", text.size(), limits.max_bytes));
  if (const std::size_t bad = invalid_utf8_at(text); bad != std::string_view::npos) {
    // Its line and column, with the line ends the parser knows ("\n", "\r\n", a lone "\r").
    int line = 1;
    std::size_t from = 0;
    for (std::size_t at = 0; at < bad;) {
      if (const std::size_t end = line_end_length(text, at)) {
        at += end;
        from = at;
        ++line;
      } else {
        ++at;
      }
    }
    throw InputError(file, line, static_cast<int>(bad - from) + 1,
                     fmt::format("byte 0x{:02X} is not UTF-8 text (save the file as UTF-8)",
                                 static_cast<unsigned char>(text[bad])));
  }
  size_t pos = 0;
  int line = 1;
  bool have_header = false;
  while (pos < text.size()) {
    // comments and blank lines
    const size_t eol = std::min(text.find_first_of("\r\n", pos), text.size());
    if (eol - pos > limits.max_line_bytes)
      throw InputError(file, line, 0, fmt::format("the line has {} bytes; the limit is {} bytes", eol - pos,
                                                  limits.max_line_bytes));
    const std::string_view stripped = trim(text.substr(pos, eol - pos));
    if (stripped.empty() || stripped.front() == '#') {
      pos = eol + line_end_length(text, eol);
      ++line;
      continue;
    }
    const int record_line = line;
    auto fields = split_record(text, pos, line, file);
    if (fields.size() > limits.max_columns)
      throw InputError(file, record_line, 0, fmt::format("the line has {} fields; the limit is {} columns",
                                                         fields.size(), limits.max_columns));
    if (table.rows.size() >= limits.max_rows)
      throw InputError(file, record_line, 0, fmt::format("more than {} data rows, the limit for a table", limits.max_rows));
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

CsvTable read_csv(const std::string& path, const CsvLimits& limits) {
  return parse_csv(read_input_file(path, limits.max_bytes), path, limits);
}

int CheckedTable::index(std::string_view name) const {
  const auto it = index_.find(std::string(name));
  return it == index_.end() ? -1 : it->second;
}

std::optional<double> CheckedTable::number(const CsvRow& row, std::string_view column) const {
  const int i = index(column);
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
  const int i = index(column);
  return i < 0 ? std::string() : row.fields[i].text;
}

int CheckedTable::column_of(const CsvRow& row, std::string_view column) const {
  const int i = index(column);
  return i >= 0 && i < static_cast<int>(row.fields.size()) ? row.fields[i].column : 0;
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
  std::vector<int> extra_index;
  std::unordered_map<std::string, int> index;  // a hash, not a scan per column: 100k columns stay linear
  index.reserve(table.header.size());
  for (size_t i = 0; i < table.header.size(); ++i) {
    const auto& h = table.header[i];
    if (h.text.empty()) add(h.line, h.column, "empty column name in the header");
    if (!index.emplace(h.text, static_cast<int>(i)).second)
      add(h.line, h.column, fmt::format("column '{}' appears twice", h.text));
    if (!h.text.empty() && !find_spec(h.text)) {
      if (schema.extra_numeric_columns) {
        extra.push_back(h.text);
        extra_index.push_back(static_cast<int>(i));
      }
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
    if (spec.required && !index.count(spec.name))
      add(table.header_line, 0,
          fmt::format("missing required column '{}'{}", spec.name,
                      spec.meaning.empty() ? "" : fmt::format(" ({})", spec.meaning)));
  if (table.rows.empty()) add(0, 0, fmt::format("no data rows: a {} needs at least one", schema.what));
  if (!errors.empty()) throw InputError(errors);

  // Unknown columns none of whose cells is a number are text columns (groupings), when allowed.
  // Per column by index (a table may have 100k columns: no search per column).
  std::vector<std::string> extra_text;
  std::vector<int> extra_text_index;
  std::vector<char> is_text(table.header.size(), 0);
  std::vector<int> numbers_in(table.header.size(), 0);  // unknown column -> its numeric cells
  if (schema.extra_text_columns) {
    std::vector<std::string> numeric;
    std::vector<int> numeric_index;
    for (size_t k = 0; k < extra.size(); ++k) {
      const auto i = static_cast<size_t>(extra_index[k]);
      int numbers = 0, texts = 0;
      for (const auto& row : table.rows) {
        const auto& cell = row.fields[i].text;
        if (cell.empty()) continue;
        (parse_number(cell) ? numbers : texts) += 1;
      }
      numbers_in[i] = numbers;
      if (numbers == 0 && texts > 0) {
        is_text[i] = 1;
        extra_text.push_back(std::move(extra[k]));
        extra_text_index.push_back(extra_index[k]);
      } else {
        numeric.push_back(std::move(extra[k]));
        numeric_index.push_back(extra_index[k]);
      }
    }
    extra = std::move(numeric);
    extra_index = std::move(numeric_index);
  }

  // Cells.
  std::vector<const ColumnSpec*> specs;
  for (const auto& h : table.header) specs.push_back(find_spec(h.text));
  for (const auto& row : table.rows) {
    for (size_t i = 0; i < table.header.size(); ++i) {
      const auto& name = table.header[i].text;
      const auto& cell = row.fields[i];
      const ColumnSpec* spec = specs[i];
      if (!spec) {  // a covariate: numeric or blank (or a text column, checked above)
        if (is_text[i]) continue;
        if (!cell.text.empty() && !parse_number(cell.text))
          add(cell.line, cell.column,
              schema.extra_text_columns
                  ? fmt::format("column '{}' is not in the {} schema and mixes numbers ({} cells) with text; "
                                "expected a number in every cell (a numeric covariate) or text in every cell "
                                "(a grouping), got '{}'",
                                name, schema.what, numbers_in[i], cell.text)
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
  checked.extra_index_ = std::move(extra_index);
  checked.extra_text_ = std::move(extra_text);
  checked.extra_text_index_ = std::move(extra_text_index);
  checked.index_ = std::move(index);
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
