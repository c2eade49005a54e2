// libFuzzer target: the strict number parsing of CSV cells and command-line flags
// (parse_number, parse_number_with_unit, parse_flag_value). The first byte picks the unit.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fmt/format.h>

#include "bench/fuzz/fuzz_checks.hpp"
#include "src/io/number.hpp"

using namespace pumpsim;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kUnits[] = {"", "m3/h", "mm", "m", "MPa", "deg", "e", "1"};
  const std::string_view unit = kUnits[data[0] % (sizeof(kUnits) / sizeof(kUnits[0]))];
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);

  const auto plain = parse_number(text);
  if (plain) {
    fuzz::require(std::isfinite(*plain), "parse_number gives a finite value");
    const auto again = parse_number(fmt::format("{}", *plain));
    fuzz::require(again && *again == *plain, "a parsed number survives printing and parsing",
                  fmt::format("{}", *plain));
    const auto with_unit = parse_number_with_unit(text, unit);
    fuzz::require(with_unit && *with_unit == *plain,
                  "a bare number is accepted where a unit is allowed");
  }
  const auto with_unit = parse_number_with_unit(text, unit);
  if (with_unit) {
    fuzz::require(std::isfinite(*with_unit), "parse_number_with_unit gives a finite value");
    const auto spelled = parse_number_with_unit(fmt::format("{} {}", *with_unit, unit), unit);
    fuzz::require(spelled && *spelled == *with_unit, "'value unit' parses back to the value");
  }
  try {
    const double v = parse_flag_value("flow-m3h", text, unit, 0.0, 1000.0);
    fuzz::require(with_unit && v == *with_unit && v >= 0.0 && v <= 1000.0,
                  "an accepted flag value is the parsed value, inside its range");
  } catch (const UsageError& e) {
    fuzz::require(std::string_view(e.what()).find("--flow-m3h") != std::string_view::npos,
                  "a rejected flag value names the flag", e.what());
    fuzz::require(!with_unit || *with_unit < 0.0 || *with_unit > 1000.0,
                  "only a non-number or an out-of-range value is rejected", e.what());
  }
  return 0;
}
