// Golden outputs: runs a pumpsim command (argument vector, posix_spawn, no shell) and compares the
// numbers it writes with the stored ones in tests/golden/<case>/, each field under a stated
// tolerance; every difference is named by file, field (JSON path or CSV row and column) and both
// values. tests/golden/README.md says what is compared and why each tolerance is what it is.
#pragma once
#include <set>
#include <string>
#include <vector>

namespace pumpsim::golden {

// How close a new number must be to the stored one: |new - old| <= relative * max(|new|, |old|)
// + absolute. A CSV cell may in addition differ by one unit in the stored cell's last printed digit
// (the file holds the number rounded to that digit: a change below it can flip the digit).
struct Tolerance {
  double relative = 1e-9;
  double absolute = 1e-300;
};

// One stored output: a command and the files of it that are compared.
struct GoldenCase {
  std::string name;                   // folder tests/golden/<name>/
  std::vector<std::string> arguments; // pumpsim's arguments; "{out}" is replaced by the output folder
  std::vector<std::string> files;     // compared files in the output folder; "stdout.json": the
                                      // command's standard output, read as JSON
  Tolerance tolerance;
  std::string why;                    // the reason for the tolerance (written to the case's README)
};

// Keys left out of every JSON comparison, wherever they stand: timings of the machine.
const std::set<std::string>& ignored_keys();

// The text with `from` replaced by `to` everywhere.
std::string replace_all(std::string text, const std::string& from, const std::string& to);

// What differs between a stored and a new file of one kind, one line per difference:
// "<file>: <field>: stored <a>, now <b> (...)". Empty when they agree.
std::vector<std::string> compare_json_text(const std::string& file, const std::string& stored,
                                           const std::string& now, const Tolerance& tolerance);
std::vector<std::string> compare_csv_text(const std::string& file, const std::string& stored,
                                          const std::string& now, const Tolerance& tolerance);
// By the file's extension (.json or .csv).
std::vector<std::string> compare_text(const std::string& file, const std::string& stored, const std::string& now,
                                      const Tolerance& tolerance);

// One unit in the last printed digit of a number as written in a CSV cell ("0.0312" -> 1e-4,
// "5.364517e-04" -> 1e-10, "12" -> 1); 0 for a cell that is not a number.
double last_digit_unit(const std::string& cell);

struct SpawnResult {
  int exit_code = -1;  // -1: did not start or was killed by a signal
  std::string output;  // standard error (and standard output when it is not kept in a file)
};
// Runs `program` with `arguments` (posix_spawn, the environment plus `extra_environment`, each
// "NAME=value"), standard output to `stdout_path` (empty: captured with standard error).
SpawnResult spawn(const std::string& program, const std::vector<std::string>& arguments,
                  const std::vector<std::string>& extra_environment, const std::string& stdout_path);

std::string read_file(const std::string& path);

}  // namespace pumpsim::golden
