#include "src/core/errors.hpp"

#include <fmt/format.h>

namespace pumpsim {

std::string Diagnostic::str() const {
  if (line <= 0) return fmt::format("{}: error: {}", file, message);
  if (column <= 0) return fmt::format("{}:{}: error: {}", file, line, message);
  return fmt::format("{}:{}:{}: error: {}", file, line, column, message);
}

static std::string join(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const auto& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += d.str();
  }
  return text;
}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

InputError::InputError(std::string file, int line, int column, std::string message)
    : InputError(std::vector<Diagnostic>{{std::move(file), line, column, std::move(message)}}) {}

}  // namespace pumpsim
