// Strict parsing of numbers from text (CSV cells, CLI flags): the whole text must be one finite
// number, optionally followed by the expected unit ("15", "15 m3/h" for --flow-m3h).
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace pumpsim {

// A finite number occupying the whole text (surrounding blanks allowed), or nullopt.
std::optional<double> parse_number(std::string_view text);

// Like parse_number, but a trailing unit equal to `unit` (after optional blanks) is accepted too.
std::optional<double> parse_number_with_unit(std::string_view text, std::string_view unit);

// Parses the value of a command-line flag such as --flow-m3h: the number, with the flag's unit
// allowed after it, inside [min, max]. Throws UsageError naming the flag and what was expected.
double parse_flag_value(std::string_view flag, std::string_view text, std::string_view unit,
                        double min, double max);

std::string_view trim(std::string_view text);

}  // namespace pumpsim
