// SPDX-License-Identifier: Apache-2.0
// Where a process that does not stop is blocked: what fbsched-launch writes
// before it sends SIGKILL, so that a hang leaves evidence (docs/deploy.md).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace fbsched::launch {

/// One line per thread of `pid`, from /proc: its name, the system call it is
/// in (by name where known, else its number) and the kernel's wait channel,
/// e.g. "thread 4711 'fbsched-plant': in futex (wchan futex_wait_queue)".
/// Empty if the process is gone or /proc cannot be read.
[[nodiscard]] std::vector<std::string> thread_states(pid_t pid);

/// Every thread's stack from `gdb -p PID -batch` (each frame at most `frames` deep),
/// if gdb is installed; gdb is killed after `timeout_s`. Empty when there is
/// no gdb or it gave nothing.
[[nodiscard]] std::string gdb_stacks(pid_t pid, int frames, double timeout_s);

}  // namespace fbsched::launch
