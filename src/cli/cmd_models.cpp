#include <fmt/format.h>

#include "src/cli/cli.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim::cli {

int cmd_models(const Args& args) {
  po::options_description options("options");
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim models",
                  "Lists every registered pressure model with one line each. Pick one by name "
                  "with --model (predict) or --models (validate, sweep).",
                  "  pumpsim models"))
    return 0;
  for (const auto& e : ModelRegistry::global().entries())
    fmt::print("{:<12} {}\n", e.name, e.summary);
  return 0;
}

}  // namespace pumpsim::cli
