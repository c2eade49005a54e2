// Running the pumpsim executable as a user does (PUMPSIM_BINARY), for the end-to-end tests of this
// area: its exit code and output, scratch folders, small text files.
#pragma once
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "tests/run_program.hpp"

namespace pumpsim_test {

namespace fs = std::filesystem;

struct Run {
  int exit_code = -1;
  std::string out;  // stdout, and stderr unless left out
};

// pumpsim with `arguments` split at spaces and started without a shell (tests/run_program.hpp):
// nothing in them is interpreted; with_stderr false: stdout only.
inline Run cli_run(const std::string& arguments, bool with_stderr = true) {
  const ProgramRun p = run_pumpsim_args(words(arguments), with_stderr);
  return {p.exit_code, p.out};
}

// A fresh scratch path (not created) under the system's temporary folder.
inline fs::path scratch(const std::string& prefix, const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (prefix + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  return p;
}

inline void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}
inline std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace pumpsim_test
