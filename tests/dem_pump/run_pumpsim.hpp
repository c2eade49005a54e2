// Runs the pumpsim executable (PUMPSIM_BINARY) with a command line (split at spaces, no shell),
// capturing stdout+stderr.
#pragma once
#include <string>

#include "tests/run_program.hpp"

struct PumpsimRun {
  int exit_code = -1;
  std::string output;
};

inline PumpsimRun run_pumpsim(const std::string& arguments) {
  const ProgramRun r = run_pumpsim_args(words(arguments));
  return {r.exit_code, r.out};
}
