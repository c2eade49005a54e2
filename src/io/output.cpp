#include "src/io/output.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>
#include <unistd.h>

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

}  // namespace

void write_file_atomic(const std::string& path, const std::string& content, Durability durability) {
  static std::atomic<unsigned> counter{0};
  const std::string tmp = fmt::format("{}.tmp-{}-{}", path, ::getpid(), counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);  // umask applies
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write '{}': {}", tmp, last_error()));
  bool ok = write_all(fd, content);
  if (ok && durability == Durability::power_loss) ok = sync_descriptor(fd);
  std::string error = ok ? "" : last_error();
  if (::close(fd) != 0 && ok) {  // close(2) can report a delayed write error (a full disk on NFS)
    ok = false;
    error = last_error();
  }
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("writing '{}' failed: {}", path, error));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", tmp, path, ec.message()));
  }
  if (durability == Durability::power_loss) sync_folder_of(path);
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

}  // namespace pumpsim
