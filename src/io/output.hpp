// Writing outputs so that an interrupted run never leaves a half-written file that looks
// complete: each file is written to a temporary name in the same folder, then renamed.
#pragma once
#include <string>

namespace pumpsim {

// What a written file must survive. A killed process: the temporary file + rename is enough (the
// kernel holds the data). A power loss or a kernel crash: the data must reach the disk before the
// rename, and the folder's new entry after it (fsync(2) of the temporary file, then of the folder):
// checkpoints, whose last file is the commit of the others.
enum class Durability { process_kill, power_loss };

// Writes `content` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void write_file_atomic(const std::string& path, const std::string& content,
                       Durability durability = Durability::process_kill);

// Flushes a file written earlier (by write_file_atomic with process_kill durability) and its
// folder's entry to the disk, fsync(2) of both: the file then survives a power loss as it is now.
// Throws std::runtime_error naming it.
void sync_to_disk(const std::string& path);

// Creates a folder (and its parents) if needed. Throws std::runtime_error naming it.
void ensure_directory(const std::string& path);

// path_a + "/" + path_b
std::string join_path(const std::string& folder, const std::string& name);

}  // namespace pumpsim
