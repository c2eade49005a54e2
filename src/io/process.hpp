// Starting another program without a shell: posix_spawn(3) with an argument vector, the program
// looked up on PATH when its name has no '/'. Nothing in an argument is interpreted ($, `, ;,
// quotes and newlines reach the program as they are).
#pragma once
#include <string>
#include <sys/types.h>
#include <vector>

namespace pumpsim {

struct ProcessOptions {
  bool merge_stderr = false;      // stderr into `out` as well (in order), else into `err`
  std::string working_directory;  // empty: this process's
  std::string input;              // written to the program's stdin (then closed); empty: /dev/null
};

struct ProcessResult {
  bool started = false;  // false: the program could not be started (`error` says why)
  int exit_code = -1;    // the exit status when it exited, -1 when a signal ended it
  int signal = 0;        // the signal that ended it, 0 when it exited
  std::string out, err;  // what it wrote to stdout and stderr
  std::string error;     // why it could not be started
};

// Runs argv[0] with the arguments argv[1..] and waits for it.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

// Starts argv[0] in the background with stdout and stderr into `log_path` (created, truncated);
// returns its pid, or -1 (errno set) when it could not be started. The caller waits for it.
pid_t spawn_process(const std::vector<std::string>& argv, const std::string& log_path);

}  // namespace pumpsim
