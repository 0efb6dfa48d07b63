// SPDX-License-Identifier: Apache-2.0
#pragma once
// Real-time priority for the thread that paces a node (--rt-priority N):
// SCHED_FIFO at priority N and all memory locked (mlockall), so neither the
// other processes of a loaded machine nor page faults delay a step. The
// host may refuse either; the answer says which and why, for the status.

#include <string>

namespace fbsched::node {

struct RealtimePriority {
  bool fifo = false;    ///< the calling thread runs under SCHED_FIFO
  bool locked = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  /// "SCHED_FIFO 50, memory locked", or what was refused and why.
  std::string text;
  [[nodiscard]] bool ok() const noexcept { return fifo && locked; }
};

/// Puts the calling thread under SCHED_FIFO at `priority` (1..99) and locks
/// the process's memory. Threads it starts later inherit the policy.
[[nodiscard]] RealtimePriority enter_realtime(int priority);

}  // namespace fbsched::node
