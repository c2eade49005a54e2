// Runs the pumpsim executable (PUMPSIM_BINARY) with a command line, capturing stdout+stderr.
#pragma once
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

struct PumpsimRun {
  int exit_code = -1;
  std::string output;
};

inline PumpsimRun run_pumpsim(const std::string& arguments) {
  PumpsimRun run;
  const std::string command = std::string(PUMPSIM_BINARY) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) run.output += buffer.data();
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}
