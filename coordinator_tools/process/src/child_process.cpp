#include "swarm/process/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <stdexcept>
#include <thread>

namespace swarm::process {
namespace {

int openForWriting(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + path);
  return fd;
}

/// The shell's convention: the exit code, or 128 + the signal that ended the process.
int exitStatus(int wait_status) {
  return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
}

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const ChildOptions& options)
    : options_(options) {
  if (argv.empty()) throw std::runtime_error("ChildProcess: empty argv");
  int pipe_fds[2] = {-1, -1};
  const bool pipe_stdout = options_.stdout_path.empty();
  if (pipe_stdout && ::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  int err_fd = -1;
  int out_fd = pipe_fds[1];
  try {
    if (!options_.stderr_path.empty()) err_fd = openForWriting(options_.stderr_path);
    if (!pipe_stdout) out_fd = openForWriting(options_.stdout_path);
  } catch (...) {
    for (int fd : {pipe_fds[0], pipe_fds[1], err_fd}) {
      if (fd >= 0) ::close(fd);
    }
    throw;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) {
    for (int fd : {pipe_fds[0], out_fd, err_fd}) {
      if (fd >= 0) ::close(fd);
    }
    throw std::runtime_error("fork failed for " + argv[0]);
  }
  if (pid_ == 0) {
    if (options_.own_process_group) ::setpgid(0, 0);
    ::dup2(out_fd, STDOUT_FILENO);
    if (err_fd >= 0) ::dup2(err_fd, STDERR_FILENO);
    if (options_.stdin_from_null) {
      const int null_fd = ::open("/dev/null", O_RDONLY);
      if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    }
    ::execv(args[0], args.data());
    _exit(127);
  }
  // Also from the parent, so signal() cannot race the child's own setpgid.
  if (options_.own_process_group) ::setpgid(pid_, pid_);
  ::close(out_fd);
  if (err_fd >= 0) ::close(err_fd);
  if (pipe_stdout) out_fd_ = pipe_fds[0];
}

ChildProcess::~ChildProcess() {
  if (!status_) terminate(options_.stop_grace_s);
  if (options_.own_process_group && pid_ > 0) ::kill(-pid_, SIGKILL);
  if (out_fd_ >= 0) ::close(out_fd_);
}

bool ChildProcess::readAvailable(std::chrono::milliseconds timeout) {
  if (out_fd_ < 0) return false;
  pollfd p{out_fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready <= 0) return ready == 0 || errno == EINTR;
  char buffer[4096];
  const ssize_t n = ::read(out_fd_, buffer, sizeof buffer);
  if (n <= 0) {
    ::close(out_fd_);
    out_fd_ = -1;
    return false;
  }
  partial_.append(buffer, static_cast<std::size_t>(n));
  std::size_t end;
  while ((end = partial_.find('\n')) != std::string::npos) {
    lines_.push_back(partial_.substr(0, end));
    partial_.erase(0, end + 1);
  }
  return true;
}

void ChildProcess::onExit(int wait_status) {
  status_ = exitStatus(wait_status);
  const auto drain_until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (out_fd_ >= 0 && std::chrono::steady_clock::now() < drain_until &&
         readAvailable(std::chrono::milliseconds(100))) {
  }
}

std::optional<int> ChildProcess::poll() { return waitExit(std::chrono::milliseconds(0)); }

std::optional<int> ChildProcess::waitExit(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!status_) {
    int wait_status = 0;
    if (::waitpid(pid_, &wait_status, WNOHANG) == pid_) {
      onExit(wait_status);
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    if (!readAvailable(std::chrono::milliseconds(20))) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return status_;
}

std::vector<std::string> ChildProcess::readLines() {
  while (out_fd_ >= 0) {
    pollfd p{out_fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0 || !readAvailable(std::chrono::milliseconds(0))) break;
  }
  std::vector<std::string> fresh(lines_.begin() + static_cast<std::ptrdiff_t>(next_unreturned_),
                                 lines_.end());
  next_unreturned_ = lines_.size();
  return fresh;
}

std::optional<std::string> ChildProcess::waitForLine(
    const std::function<bool(const std::string&)>& match, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    for (; next_unreturned_ < lines_.size(); ++next_unreturned_) {
      if (match(lines_[next_unreturned_])) return lines_[next_unreturned_++];
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !readAvailable(left)) return std::nullopt;
  }
}

void ChildProcess::signal(int sig) {
  if (options_.own_process_group && pid_ > 0) {
    ::kill(-pid_, sig);
  } else if (!status_ && pid_ > 0) {
    ::kill(pid_, sig);
  }
}

int ChildProcess::terminate(double grace_s) {
  if (poll()) return *status_;
  if (grace_s > 0.0) {
    signal(SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (std::chrono::steady_clock::now() < deadline) {
      if (poll()) return *status_;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  signal(SIGKILL);
  int wait_status = 0;
  ::waitpid(pid_, &wait_status, 0);
  onExit(wait_status);
  return *status_;
}

std::string executableDir() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  std::string path(buf, static_cast<std::size_t>(n));
  return path.substr(0, path.find_last_of('/'));
}

}  // namespace swarm::process
