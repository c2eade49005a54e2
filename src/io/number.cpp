#include "src/io/number.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <string>

#include "src/core/errors.hpp"

namespace pumpsim {

std::string_view trim(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

// Scans the longest prefix of the form [sign] digits [. digits] [(e|E) [sign] digits] (decimal
// only: no "inf", "nan" or hex floats) and returns its value and length.
static std::optional<std::pair<double, size_t>> parse_prefix(std::string_view text) {
  size_t i = 0;
  const auto digits = [&] {
    const size_t from = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
    return i - from;
  };
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  size_t mantissa = digits();
  if (i < text.size() && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return std::nullopt;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    const size_t mark = i;
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) i = mark;  // "5 e" or "5em": the e belongs to what follows
  }
  if (i > 400) return std::nullopt;
  const std::string number(text.substr(0, i));
  errno = 0;
  const double value = std::strtod(number.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return std::make_pair(value, i);
}

std::optional<double> parse_number(std::string_view text) {
  text = trim(text);
  const auto parsed = parse_prefix(text);
  if (!parsed || parsed->second != text.size()) return std::nullopt;
  return parsed->first;
}

std::optional<double> parse_number_with_unit(std::string_view text, std::string_view unit) {
  text = trim(text);
  const auto parsed = parse_prefix(text);
  if (!parsed) return std::nullopt;
  const std::string_view rest = trim(text.substr(parsed->second));
  if (rest.empty() || (!unit.empty() && rest == unit)) return parsed->first;
  return std::nullopt;
}

double parse_flag_value(std::string_view flag, std::string_view text, std::string_view unit,
                        double min, double max) {
  const auto value = parse_number_with_unit(text, unit);
  const std::string unit_note = unit.empty() ? "" : fmt::format(" (in {})", unit);
  if (!value)
    throw UsageError(fmt::format("--{}: expected a number{}, got '{}'", flag, unit_note, text));
  if (*value < min || *value > max)
    throw UsageError(fmt::format("--{}: {} is out of range; expected {} to {}{}", flag, *value,
                                 min, max, unit_note));
  return *value;
}

}  // namespace pumpsim
