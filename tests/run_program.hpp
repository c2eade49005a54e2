// The tests' one way to run a program: an argument vector, no shell (src/io/process.hpp), its
// output and exit code captured. `words("a b c")` splits a command line at spaces only: nothing
// in it is interpreted, so a test that needs a $, a quote or a space in one argument passes a vector.
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "src/io/process.hpp"

struct ProgramRun {
  int exit_code = -1;  // -1 when it did not exit normally (a signal) or did not start
  std::string out;     // stdout (and stderr after it when merged)
  std::string err;
};

inline std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

// Runs argv; with merge_stderr the program's stderr goes into `out` too (in order).
inline ProgramRun run_program(const std::vector<std::string>& argv, bool merge_stderr = true,
                              const std::string& working_directory = {}) {
  pumpsim::ProcessOptions options;
  options.merge_stderr = merge_stderr;
  options.working_directory = working_directory;
  const pumpsim::ProcessResult r = pumpsim::run_process(argv, options);
  ProgramRun run;
  run.exit_code = r.started && r.signal == 0 ? r.exit_code : -1;
  run.out = r.out;
  run.err = r.started ? r.err : r.error;
  return run;
}

// pumpsim (PUMPSIM_BINARY) with these arguments.
inline ProgramRun run_pumpsim_args(std::vector<std::string> args, bool merge_stderr = true) {
  args.insert(args.begin(), PUMPSIM_BINARY);
  return run_program(args, merge_stderr);
}
