#include "src/io/process.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace pumpsim {

namespace {

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  out.reserve(argv.size() + 1);
  for (const auto& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

// The exit status of a waited-for child into `r`.
void wait_into(pid_t pid, ProcessResult& r) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
}

struct FileActions {
  posix_spawn_file_actions_t actions;
  FileActions() { posix_spawn_file_actions_init(&actions); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
};

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options) {
  ProcessResult r;
  if (argv.empty()) {
    r.error = "no program given";
    return r;
  }
  int out_pipe[2], err_pipe[2], in_pipe[2] = {-1, -1};
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) {
    r.error = std::strerror(errno);
    return r;
  }
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    r.error = std::strerror(errno);
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return r;
  }
  const bool has_input = !options.input.empty();
  if (has_input && ::pipe2(in_pipe, O_CLOEXEC) != 0) {
    r.error = std::strerror(errno);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) ::close(fd);
    return r;
  }
  FileActions fa;
  if (has_input)
    posix_spawn_file_actions_adddup2(&fa.actions, in_pipe[0], STDIN_FILENO);
  else
    posix_spawn_file_actions_addopen(&fa.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa.actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa.actions, options.merge_stderr ? out_pipe[1] : err_pipe[1], STDERR_FILENO);
  if (!options.working_directory.empty())
    posix_spawn_file_actions_addchdir_np(&fa.actions, options.working_directory.c_str());
  auto args = c_argv(argv);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], &fa.actions, nullptr, args.data(), environ);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (has_input) ::close(in_pipe[0]);
  if (rc != 0) {
    r.error = std::strerror(rc);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    if (has_input) ::close(in_pipe[1]);
    return r;
  }
  r.started = true;
  // Feeds stdin and drains both pipes together (a child blocked on a full pipe never ends).
  std::size_t written = 0;
  int in_fd = has_input ? in_pipe[1] : -1;
  if (in_fd >= 0) ::fcntl(in_fd, F_SETFL, O_NONBLOCK);
  struct sigaction ignore {}, old {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old);  // a child that stops reading its input must not kill us
  int open_fds = 2;
  bool out_open = true, err_open = true;
  while (open_fds > 0 || in_fd >= 0) {
    pollfd fds[3];
    int n = 0;
    int i_out = -1, i_err = -1, i_in = -1;
    if (out_open) { fds[n] = {out_pipe[0], POLLIN, 0}; i_out = n++; }
    if (err_open) { fds[n] = {err_pipe[0], POLLIN, 0}; i_err = n++; }
    if (in_fd >= 0) { fds[n] = {in_fd, POLLOUT, 0}; i_in = n++; }
    if (::poll(fds, static_cast<nfds_t>(n), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    char buffer[8192];
    const auto drain = [&](int index, int fd, bool& open, std::string& into) {
      if (index < 0 || !(fds[index].revents & (POLLIN | POLLHUP | POLLERR))) return;
      const ssize_t got = ::read(fd, buffer, sizeof buffer);
      if (got > 0) {
        into.append(buffer, static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        open = false;
        --open_fds;
      }
    };
    drain(i_out, out_pipe[0], out_open, r.out);
    drain(i_err, err_pipe[0], err_open, r.err);
    if (i_in >= 0 && (fds[i_in].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t put = ::write(in_fd, options.input.data() + written, options.input.size() - written);
      if (put > 0) written += static_cast<std::size_t>(put);
      if ((put < 0 && errno != EAGAIN && errno != EINTR) || written == options.input.size()) {
        ::close(in_fd);
        in_fd = -1;
      }
    }
  }
  if (in_fd >= 0) ::close(in_fd);
  ::sigaction(SIGPIPE, &old, nullptr);
  ::close(out_pipe[0]);
  ::close(err_pipe[0]);
  wait_into(pid, r);
  return r;
}

pid_t spawn_process(const std::vector<std::string>& argv, const std::string& log_path) {
  if (argv.empty()) {
    errno = EINVAL;
    return -1;
  }
  FileActions fa;
  posix_spawn_file_actions_addopen(&fa.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa.actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW, 0644);
  posix_spawn_file_actions_adddup2(&fa.actions, STDOUT_FILENO, STDERR_FILENO);
  auto args = c_argv(argv);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], &fa.actions, nullptr, args.data(), environ);
  if (rc != 0) {
    errno = rc;
    return -1;
  }
  return pid;
}

}  // namespace pumpsim
