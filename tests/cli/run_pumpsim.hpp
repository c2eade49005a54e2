// Running the pumpsim executable as a user does (PUMPSIM_BINARY), for the end-to-end tests of this
// area: its exit code and output, scratch folders, small text files.
#pragma once
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace pumpsim_test {

namespace fs = std::filesystem;

struct Run {
  int exit_code = -1;
  std::string out;  // stdout, and stderr unless left out
};

inline Run pumpsim(const std::string& arguments, bool with_stderr = true) {
  const std::string command =
      std::string(PUMPSIM_BINARY) + " " + arguments + (with_stderr ? " 2>&1" : " 2>/dev/null");
  Run r;
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe);
  std::array<char, 4096> buffer{};
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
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
