// SPDX-License-Identifier: Apache-2.0
#include "fbsched/launch/hang.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string_view>

extern char** environ;

namespace fbsched::launch {
namespace {
std::string first_line(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string s;
  std::getline(in, s);
  return s;
}

// The blocking calls a hung component is likely to be in (x86-64 and arm64 numbers).
std::string syscall_name(long nr) {
#if defined(__x86_64__)
  constexpr std::array<std::pair<long, std::string_view>, 18> kNames{{
      {0, "read"},
      {1, "write"},
      {7, "poll"},
      {23, "select"},
      {35, "nanosleep"},
      {44, "sendto"},
      {45, "recvfrom"},
      {46, "sendmsg"},
      {47, "recvmsg"},
      {61, "wait4"},
      {202, "futex"},
      {230, "clock_nanosleep"},
      {232, "epoll_wait"},
      {270, "pselect6"},
      {271, "ppoll"},
      {281, "epoll_pwait"},
      {299, "recvmmsg"},
      {307, "sendmmsg"},
  }};
#elif defined(__aarch64__)
  constexpr std::array<std::pair<long, std::string_view>, 13> kNames{{
      {63, "read"},
      {64, "write"},
      {72, "pselect6"},
      {73, "ppoll"},
      {98, "futex"},
      {101, "nanosleep"},
      {115, "clock_nanosleep"},
      {206, "sendto"},
      {207, "recvfrom"},
      {211, "sendmsg"},
      {212, "recvmsg"},
      {22, "epoll_pwait"},
      {260, "wait4"},
  }};
#else
  constexpr std::array<std::pair<long, std::string_view>, 0> kNames{};
#endif
  for (const auto& [n, name] : kNames)
    if (n == nr) return std::string(name);
  return "system call " + std::to_string(nr);
}
}  // namespace

std::vector<std::string> thread_states(pid_t pid) {
  std::vector<std::string> out;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  std::error_code ec;
  for (const auto& t : std::filesystem::directory_iterator(tasks, ec)) {
    const auto tid = t.path().filename().string();
    const std::string comm = first_line(t.path() / "comm");
    const std::string sys = first_line(t.path() / "syscall");
    const std::string wchan = first_line(t.path() / "wchan");
    std::string where;
    if (sys == "running") {
      where = "running";
    } else if (!sys.empty() && sys.front() != '-') {
      char* end = nullptr;
      const long nr = std::strtol(sys.c_str(), &end, 10);
      where = end != sys.c_str() ? "in " + syscall_name(nr) : "in " + sys;
    } else {
      where = sys.empty() ? "state unknown" : "not in a system call";
    }
    if (!wchan.empty() && wchan != "0") where += " (wchan " + wchan + ")";
    out.push_back("thread " + tid + " '" + comm + "': " + where);
  }
  return out;
}

std::string gdb_stacks(pid_t pid, int frames, double timeout_s) {
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) return {};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // The launcher blocks SIGCHLD and the stop signals for its signalfd: gdb needs them back.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const std::string p = std::to_string(pid);
  const std::string bt = "thread apply all bt " + std::to_string(frames);
  std::array<std::string, 7> args{"gdb", "-p", p, "-batch", "-nx", "-ex", bt};
  std::array<char*, 8> argv{};
  for (std::size_t i = 0; i < args.size(); ++i) argv[i] = args[i].data();
  pid_t child = -1;
  // posix_spawnp searches PATH: no gdb installed is a failed spawn, and no stacks.
  const int rc = posix_spawnp(&child, "gdb", &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  ::close(pipefd[1]);
  if (rc != 0) {
    ::close(pipefd[0]);
    return {};
  }
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long long>(timeout_s * 1e3));
  char buf[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) break;
    pollfd fd{pipefd[0], POLLIN, 0};
    const int n = ::poll(&fd, 1, static_cast<int>(left));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    const ssize_t got = ::read(pipefd[0], buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;  // gdb finished
    if (text.size() < (1u << 20)) text.append(buf, static_cast<std::size_t>(got));
  }
  ::close(pipefd[0]);
  ::kill(child, SIGKILL);  // done or out of time: gdb detaches when killed
  int st = 0;
  while (::waitpid(child, &st, 0) < 0 && errno == EINTR) {
  }
  return text;
}

}  // namespace fbsched::launch
