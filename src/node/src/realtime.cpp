// SPDX-License-Identifier: Apache-2.0
#include "fbsched/node/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fbsched::node {
namespace {

std::string limit_text(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0) return "unknown";
  return r.rlim_cur == RLIM_INFINITY ? std::string("unlimited") : std::to_string(r.rlim_cur);
}

}  // namespace

RealtimePriority enter_realtime(int priority) {
  RealtimePriority r;
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  std::string fifo_text, lock_text;
  if (priority < lo || priority > hi) {
    fifo_text = "SCHED_FIFO priority " + std::to_string(priority) + " is outside " +
                std::to_string(lo) + ".." + std::to_string(hi);
  } else {
    sched_param p{};
    p.sched_priority = priority;
    const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    r.fifo = e == 0;
    if (r.fifo)
      fifo_text = "SCHED_FIFO " + std::to_string(priority);
    else if (e == EPERM)
      fifo_text = "SCHED_FIFO " + std::to_string(priority) +
                  " refused: no permission (needs CAP_SYS_NICE or RLIMIT_RTPRIO >= " +
                  std::to_string(priority) + ", here " + limit_text(RLIMIT_RTPRIO) +
                  "; a container may also need a real-time CPU budget)";
    else
      fifo_text = "SCHED_FIFO " + std::to_string(priority) + " refused: " + std::strerror(e);
  }
  rlimit mem{};
  const bool bounded =
      getrlimit(RLIMIT_MEMLOCK, &mem) == 0 && mem.rlim_cur != RLIM_INFINITY && geteuid() != 0;
  if (bounded) {
    // MCL_FUTURE under a finite limit makes later allocations fail once it is reached.
    lock_text = "mlockall skipped: RLIMIT_MEMLOCK is " + limit_text(RLIMIT_MEMLOCK) +
                " bytes (ulimit -l unlimited, or CAP_IPC_LOCK, to lock memory)";
  } else if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.locked = true;
    lock_text = "memory locked";
  } else {
    const int e = errno;
    lock_text = std::string("mlockall refused: ") + std::strerror(e) +
                (e == EPERM || e == ENOMEM
                     ? " (needs CAP_IPC_LOCK or RLIMIT_MEMLOCK above the process size, here " +
                           limit_text(RLIMIT_MEMLOCK) + " bytes)"
                     : "");
  }
  r.text = fifo_text + ", " + lock_text;
  if (!r.fifo) r.text += "; running under the normal scheduler";
  return r;
}

}  // namespace fbsched::node
