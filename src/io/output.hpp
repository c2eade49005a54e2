// Writing outputs so that an interrupted run never leaves a half-written file that looks
// complete: each file is written to a temporary name in the same folder, then renamed.
#pragma once
#include <string>
#include <sys/types.h>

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

// A file name made from a data value (a mix id, a column name): ASCII letters, digits, '-' and '_' kept,
// anything else '_'; when something was replaced, "-" and 8 hex digits of a hash of the original
// follow, so that two different values never share a file ("w/c" and "w_c" differ).
std::string safe_file_name(const std::string& text);

// A file of this process beside `final_path`, made by mkstemp(3) (O_EXCL: never an existing file
// nor a planted link), removed unless commit() renames it to `final_path`.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& final_path);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return path_; }
  int descriptor() const { return fd_; }
  void commit(Durability durability = Durability::process_kill);  // closes and renames; throws

 private:
  std::string final_, path_;
  int fd_ = -1;
  bool committed_ = false;
};

// An output folder written whole: the command writes into path(), a fresh folder beside the final
// one (mkdtemp(3): ".NAME.tmp-XXXXXX"); commit() puts it in place in one step (renameat2 with
// RENAME_EXCHANGE when a folder of that name exists: the old one then goes, with every file of the
// earlier run). Killed at any moment, the final name holds either the old folder whole or the new
// one whole. A lock beside it (".NAME.lock", flock(2)) refuses a second run into the same folder
// (InfeasibleError) while this one lives. Not committed, the staging folder is removed: a refused
// or failed run writes nothing under the final name.
class OutputFolder {
 public:
  explicit OutputFolder(const std::string& final_path);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  const std::string& path() const { return staging_; }
  const std::string& final_path() const { return final_; }
  void commit();

 private:
  std::string final_, staging_;
  int lock_fd_ = -1;
  std::string lock_path_;
  bool committed_ = false;
};

// Holds the lock of an output folder that is written in place (a DEM run's folder with its
// checkpoints): ".NAME.lock" beside it, flock(2); InfeasibleError when another run holds it.
class FolderLock {
 public:
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace pumpsim
