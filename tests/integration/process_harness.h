#pragma once
// Test harness: runs a real program as a child process with extra environment variables, collects
// its stdout lines, and stops it (SIGTERM or SIGKILL). Used by the multi-process tests only.
#include <sys/types.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace tunnelfly::testing {

class ChildProcess {
 public:
  // Starts argv[0] (a path) with the current environment plus `env`. Throws std::runtime_error.
  ChildProcess(std::vector<std::string> argv, const std::map<std::string, std::string>& env);
  ~ChildProcess();  // SIGKILL if still running

  // The first stdout line containing `needle` within timeout_s, or nullopt.
  std::optional<std::string> wait_for_line(const std::string& needle, double timeout_s);
  void terminate();  // SIGTERM and wait
  void kill();       // SIGKILL and wait
  bool running();
  // Waits up to timeout_s for the child to exit by itself; true if it did.
  bool wait_exit(double timeout_s);
  // The raw waitpid status (use WIFEXITED/WEXITSTATUS); -1 while running.
  int exit_status() const { return exit_status_; }
  pid_t pid() const { return pid_; }
  std::string output() const;

 private:
  void reap(int signal);
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  int exit_status_ = -1;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::string> lines_;
};

// A TCP port on 127.0.0.1 that was free a moment ago.
int free_local_port();

// Path of a built program next to the test binaries: $TUNNELFLY_BINARY_DIR/<relative>.
std::string built_program(const std::string& relative);

}  // namespace tunnelfly::testing
