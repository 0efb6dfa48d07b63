// SPDX-License-Identifier: Apache-2.0
#pragma once
// A child process for multi-process tests: its own process group, stdout on a
// pipe, and always killed (SIGKILL to the group) and reaped when the guard
// goes out of scope, whatever path the test takes.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace fbsched::test {

class ChildProcess {
 public:
  /// Starts argv[0] with `argv`, adding `env` ("NAME=value") to the environment.
  /// With `merge_stderr`, stderr goes to the same pipe as stdout.
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env = {},
               bool merge_stderr = false);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Next stdout line, or nullopt on timeout or end of output.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  /// Reads lines until one starts with `prefix`; returns it, or nullopt.
  std::optional<std::string> wait_for_line(const std::string& prefix,
                                           std::chrono::milliseconds timeout);
  /// Writes `line` and a newline to the child's stdin.
  void write_line(const std::string& line);
  /// Everything read so far, for failure messages.
  [[nodiscard]] const std::string& transcript() const { return transcript_; }
  /// kill -9 of the whole group, then reap.
  void kill9();
  /// Exit status (or 128 + signal), or nullopt if it is still running after `timeout`.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  int in_fd_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  std::string buffer_;
  std::vector<std::string> skipped_;  // lines read by wait_for_line that did not match yet
  std::string transcript_;
};

}  // namespace fbsched::test
