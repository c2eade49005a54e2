// The CLI's side of the library's parameter names (src/core/errors.hpp, param()): a message from the
// library names the parameter between backquotes (`mp_diameter_m`); the CLI shows the flag that sets
// it (--mp-diameter-mm), in one place, for every command's errors (app.cpp).
#pragma once
#include <string>

namespace pumpsim::cli {

// `text` with every `parameter` of the table below replaced by its flag; other backquoted words
// (commands such as `pumpsim dem resume DIR`) are left as they are.
std::string with_flag_names(const std::string& text);

// The flag of a library parameter ("" when the CLI has none).
std::string flag_of_parameter(const std::string& parameter);

}  // namespace pumpsim::cli
