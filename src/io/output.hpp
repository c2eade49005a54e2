// Writing outputs so that an interrupted run never leaves a half-written file that looks
// complete: each file is written to a temporary name in the same folder, then renamed.
#pragma once
#include <string>

namespace pumpsim {

// Writes `content` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void write_file_atomic(const std::string& path, const std::string& content);

// Creates a folder (and its parents) if needed. Throws std::runtime_error naming it.
void ensure_directory(const std::string& path);

// path_a + "/" + path_b
std::string join_path(const std::string& folder, const std::string& name);

}  // namespace pumpsim
