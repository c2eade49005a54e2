#include "src/io/output.hpp"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "src/core/errors.hpp"

namespace pumpsim {

namespace {

std::string last_error() { return std::strerror(errno); }

// fsync(2) of an open file or folder; false (errno set) when it failed.
bool sync_descriptor(int fd) {
  while (::fsync(fd) != 0)
    if (errno != EINTR) return false;
  return true;
}

// fsync(2) of the folder holding `path`: makes a rename into it (or a new entry) durable.
void sync_folder_of(const std::string& path) {
  std::string folder = std::filesystem::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot open the folder '{}' to sync it: {}", folder, last_error()));
  const bool synced = sync_descriptor(fd);
  const std::string error = synced ? "" : last_error();
  ::close(fd);
  if (!synced) throw std::runtime_error(fmt::format("cannot sync the folder '{}' to the disk: {}", folder, error));
}

// Writes all of `content` to fd (write(2) may take less than asked, or be interrupted).
bool write_all(int fd, const std::string& content) {
  std::size_t at = 0;
  while (at < content.size()) {
    const ssize_t n = ::write(fd, content.data() + at, content.size() - at);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    at += static_cast<std::size_t>(n);
  }
  return true;
}

// The process's umask (read once: umask(2) can only be read by setting it).
mode_t process_umask() {
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return mask;
}

}  // namespace

TemporaryFile::TemporaryFile(const std::string& final_path) : final_(final_path) {
  std::string pattern = final_path + ".tmp-XXXXXX";
  fd_ = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot write '{}': {}", pattern, last_error()));
  path_ = pattern;
  ::fchmod(fd_, 0666 & ~process_umask());  // mkstemp makes 0600; outputs are shared like any file
}

TemporaryFile::~TemporaryFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(path_.c_str());
}

void TemporaryFile::commit(Durability durability) {
  bool ok = true;
  std::string error;
  if (durability == Durability::power_loss && !sync_descriptor(fd_)) {
    ok = false;
    error = last_error();
  }
  if (::close(fd_) != 0 && ok) {  // close(2) can report a delayed write error (a full disk on NFS)
    ok = false;
    error = last_error();
  }
  fd_ = -1;
  if (!ok) throw std::runtime_error(fmt::format("writing '{}' failed: {}", final_, error));
  if (::rename(path_.c_str(), final_.c_str()) != 0)
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", path_, final_, last_error()));
  committed_ = true;
  if (durability == Durability::power_loss) sync_folder_of(final_);
}

void write_file_atomic(const std::string& path, const std::string& content, Durability durability) {
  TemporaryFile tmp(path);
  if (!write_all(tmp.descriptor(), content))
    throw std::runtime_error(fmt::format("writing '{}' failed: {}", path, last_error()));
  tmp.commit(durability);
}

void sync_to_disk(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot open '{}' to sync it: {}", path, last_error()));
  const bool synced = sync_descriptor(fd);
  const std::string error = synced ? "" : last_error();
  ::close(fd);
  if (!synced) throw std::runtime_error(fmt::format("cannot sync '{}' to the disk: {}", path, error));
  sync_folder_of(path);
}

void ensure_directory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path))
    throw std::runtime_error(fmt::format("cannot create the output folder '{}': {}", path,
                                         ec ? ec.message() : "not a folder"));
}

std::string join_path(const std::string& folder, const std::string& name) {
  return (std::filesystem::path(folder) / name).string();
}

std::string safe_file_name(const std::string& text) {
  std::string out;
  bool changed = text.empty();
  for (char ch : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(ch)) && static_cast<unsigned char>(ch) < 0x80;
    const bool kept = keep || ch == '-' || ch == '_';
    out += kept ? ch : '_';
    changed = changed || !kept;
  }
  if (out.size() > 64) {  // a file name has at most 255 bytes; a column name has no such bound
    out.resize(64);
    changed = true;
  }
  if (!changed) return out;
  std::uint32_t hash = 2166136261u;  // FNV-1a of the original
  for (unsigned char ch : text) hash = (hash ^ ch) * 16777619u;
  return fmt::format("{}-{:08x}", out, hash);
}

namespace {

namespace fs = std::filesystem;

// ".NAME.SUFFIX" beside `final_path` (its parent folder made if missing).
std::string beside(const std::string& final_path, const std::string& suffix) {
  fs::path p = fs::path(final_path);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();  // "out/report/" -> "out/report"
  const fs::path parent = p.parent_path();
  return (parent / ("." + p.filename().string() + "." + suffix)).string();
}

std::string trimmed(const std::string& final_path) {
  fs::path p = fs::path(final_path);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();
  return p.string();
}

// Takes the lock file `path` (flock, not blocking). Returns its descriptor; InfeasibleError when
// another process holds it. The lock file is removed by its holder at the end, so the file locked
// must still be the one under that name (else another holder removed it meanwhile: retry).
int take_lock(const std::string& path, const std::string& folder) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) throw std::runtime_error(fmt::format("cannot make the lock file '{}': {}", path, last_error()));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd);
      if (error == EWOULDBLOCK)
        throw InfeasibleError(fmt::format("another pumpsim run is writing into '{}' (it holds '{}'); wait for it "
                                          "or choose another {}", folder, path, param("out_dir")));
      throw std::runtime_error(fmt::format("cannot lock '{}': {}", path, std::strerror(error)));
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      const std::string pid = fmt::format("{}\n", ::getpid());
      if (::ftruncate(fd, 0) == 0) (void)!::write(fd, pid.data(), pid.size());
      return fd;
    }
    ::close(fd);
  }
  throw std::runtime_error(fmt::format("cannot lock '{}': it keeps changing", path));
}

void release_lock(int fd, const std::string& path) {
  if (fd < 0) return;
  ::unlink(path.c_str());  // while still held: a waiting run then finds a new file
  ::close(fd);
}

// Removes the staging folders that killed runs left beside `final_path` (the lock is held: no live
// run owns them).
void remove_stale_staging(const std::string& final_path) {
  const fs::path p(trimmed(final_path));
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string prefix = "." + p.filename().string() + ".tmp-";
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() == prefix.size() + 6 && name.compare(0, prefix.size(), prefix) == 0 &&
        it->is_directory(ec) && !it->is_symlink(ec)) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

}  // namespace

OutputFolder::OutputFolder(const std::string& final_path) {
  std::error_code cwd_error;
  const fs::path cwd = fs::current_path(cwd_error);
  const fs::path normal = trimmed(fs::absolute(final_path).lexically_normal().string());
  // The folder is replaced whole: never the folder this process (or its shell) stands in, nor /.
  const fs::path from_out = cwd_error ? fs::path() : cwd.lexically_relative(normal);  // "." or "a/b": inside it
  if (normal == normal.root_path() || (!from_out.empty() && from_out.native().rfind("..", 0) != 0))
    throw InfeasibleError(fmt::format("{}: '{}' is the current folder or holds it; the output folder is replaced "
                                      "whole, so give a folder of its own (e.g. out/report)", param("out_dir"), final_path));
  final_ = trimmed(final_path);
  const fs::path parent = fs::path(final_).parent_path();
  if (!parent.empty()) ensure_directory(parent.string());
  std::error_code ec;
  if (fs::is_symlink(final_, ec))
    throw InfeasibleError(fmt::format("{}: '{}' is a symbolic link; give the folder itself", param("out_dir"), final_path));
  if (fs::exists(final_, ec) && !fs::is_directory(final_, ec))
    throw InfeasibleError(fmt::format("{}: '{}' exists and is not a folder", param("out_dir"), final_path));
  lock_path_ = beside(final_, "lock");
  lock_fd_ = take_lock(lock_path_, final_);
  remove_stale_staging(final_);
  std::string pattern = beside(final_, "tmp-XXXXXX");
  if (!::mkdtemp(pattern.data())) {
    const std::string error = last_error();
    release_lock(lock_fd_, lock_path_);
    throw std::runtime_error(fmt::format("cannot make a folder beside '{}': {}", final_, error));
  }
  ::chmod(pattern.c_str(), 0777 & ~process_umask());  // mkdtemp makes 0700
  staging_ = pattern;
}

OutputFolder::~OutputFolder() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
  release_lock(lock_fd_, lock_path_);
}

void OutputFolder::commit() {
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    // One step: the new folder takes the name, the old one takes the staging name and goes.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0)
      throw std::runtime_error(fmt::format("cannot put '{}' in place of '{}': {}", staging_, final_, last_error()));
    committed_ = true;
    fs::remove_all(staging_, ec);  // the old folder
    if (ec)
      std::fprintf(stderr, "warning: cannot remove the earlier output '%s': %s\n", staging_.c_str(),
                   ec.message().c_str());
  } else {
    if (::rename(staging_.c_str(), final_.c_str()) != 0)
      throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", staging_, final_, last_error()));
    committed_ = true;
  }
}

FolderLock::FolderLock(const std::string& folder) : path_(beside(trimmed(folder), "lock")) {
  const fs::path parent = fs::path(trimmed(folder)).parent_path();
  if (!parent.empty()) ensure_directory(parent.string());
  fd_ = take_lock(path_, trimmed(folder));
}

FolderLock::~FolderLock() { release_lock(fd_, path_); }

}  // namespace pumpsim
