#pragma once
/// Child processes of the launcher, the benches and the multi-process tests: started by
/// fork/exec, stdout to a file or a pipe read line by line, ended only by their own PID (or
/// their own process group), always reaped.
///
/// Exit status convention (like a shell's $?): the exit code when the child exited, 128 + the
/// signal number when a signal ended it (SIGKILL: 137, SIGTERM: 143). The exec failing gives 127.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarm::process {

/// Where a child's streams go and how it is stopped.
struct ChildOptions {
  /// File for the child's stdout (created or truncated); empty: a pipe the parent reads with
  /// readLines() or waitForLine().
  std::string stdout_path;
  /// File for the child's stderr (created or truncated); empty: the parent's stderr.
  std::string stderr_path;
  /// stdin from /dev/null (a child never waits on the parent's terminal); false: inherited.
  bool stdin_from_null = true;
  /// The child leads a new process group (its PID) and signals go to the group, so a wrapper's
  /// own children (e.g. `fastdds discovery` runs fast-discovery-server) are ended too.
  bool own_process_group = false;
  /// When the owner is destroyed with the child still running: SIGTERM, up to this many wall
  /// seconds, then SIGKILL; 0 sends SIGKILL at once.
  double stop_grace_s = 2.0;
};

/// Owns one child process. Not thread-safe; use from one thread.
class ChildProcess {
 public:
  /// Starts argv[0] (a path) with argv. Throws std::runtime_error if a file cannot be opened,
  /// or pipe or fork fails.
  explicit ChildProcess(const std::vector<std::string>& argv, const ChildOptions& options = {});
  /// Stops a still-running child (see ChildOptions::stop_grace_s), SIGKILLs its process group
  /// if it has one (the group may outlive its leader), and reaps it.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The child's PID.
  pid_t pid() const { return pid_; }
  /// The exit status (see the file comment) once the child has ended, without waiting; same
  /// as waitExit(0 ms).
  std::optional<int> poll();
  /// Waits up to `timeout` for the child to exit, reading its stdout pipe meanwhile; returns
  /// the exit status, or nullopt if it is still running. Once it exited, what it wrote is
  /// collected (for at most a second, in case a descendant still holds the pipe).
  std::optional<int> waitExit(std::chrono::milliseconds timeout);
  /// Lines the stdout pipe completed that neither readLines() nor waitForLine() has returned
  /// yet (reads what is available, never waits).
  std::vector<std::string> readLines();
  /// Waits up to `timeout` for a not yet returned stdout line satisfying `match`; returns it,
  /// or nullopt on timeout or end of output. Lines skipped on the way stay in lines().
  std::optional<std::string> waitForLine(const std::function<bool(const std::string&)>& match,
                                         std::chrono::milliseconds timeout);
  /// Every stdout line read so far.
  const std::vector<std::string>& lines() const { return lines_; }
  /// Sends a signal to the child, or to its group when it leads one.
  void signal(int sig);
  /// SIGTERM, up to grace_s wall seconds, then SIGKILL; returns the exit status.
  int terminate(double grace_s);

 private:
  /// Reads the pipe once, waiting up to `timeout`; false once the pipe is closed (or absent).
  bool readAvailable(std::chrono::milliseconds timeout);
  /// Records the exit status and collects the remaining output.
  void onExit(int wait_status);

  ChildOptions options_;
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::optional<int> status_;
  std::string partial_;
  std::vector<std::string> lines_;
  std::size_t next_unreturned_ = 0;
};

/// Directory of the running executable (its siblings are the other tools).
std::string executableDir();

}  // namespace swarm::process
