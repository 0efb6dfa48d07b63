// SPDX-License-Identifier: Apache-2.0
#include "fbsched/launch/supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

#include "fbsched/launch/hang.hpp"
#include "fbsched/launch/status.hpp"

extern char** environ;  // NOLINT: POSIX declares it nowhere else

namespace fbsched::launch {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

Clock::duration from_seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

// Owns a file descriptor.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) reset(std::exchange(o.fd_, -1));
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  [[nodiscard]] int get() const noexcept { return fd_; }
  [[nodiscard]] bool open() const noexcept { return fd_ >= 0; }
  void reset(int fd = -1) noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

void write_all(int fd, std::string_view s) noexcept {
  while (!s.empty()) {
    const ssize_t n = ::write(fd, s.data(), s.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // A closed terminal must not stop the supervisor from cleaning up.
    }
    s.remove_prefix(static_cast<std::size_t>(n));
  }
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string signal_name(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

// Control characters would break the live display's cursor arithmetic.
std::string printable(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return s;
}

// Cuts to `width` bytes without splitting a UTF-8 sequence.
std::string cut(std::string s, std::size_t width) {
  if (s.size() <= width) return s;
  std::size_t n = width;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  s.resize(n);
  return s;
}

std::string pad(const std::string& s, std::size_t w) {
  return s.size() >= w ? s : s + std::string(w - s.size(), ' ');
}

constexpr std::size_t kTailLines = 5;
// A child that never prints a newline still gets its output logged.
constexpr std::size_t kMaxLine = 64 * 1024;
constexpr auto kLiveInterval = std::chrono::milliseconds(200);
constexpr auto kProgressInterval = std::chrono::seconds(1);
// After SIGKILL, how long to wait for the kernel to deliver it before giving up.
constexpr auto kReapLimit = std::chrono::seconds(5);
// A hung process's threads shown on the console (all go to its log), and the hung processes
// whose gdb stacks are taken (15 s each at most).
constexpr std::size_t kHangThreads = 8;
constexpr int kHangStacks = 2;

struct Stream {
  Fd fd;
  std::string buf;
};

struct Child {
  const ProcessSpec* spec = nullptr;
  std::filesystem::path log_path;
  Fd log;
  pid_t pid = 0;
  bool started = false, reaped = false, group_alive = false, term_sent = false, killed = false;
  bool ready = false;  // printed its ready_line (if it has one)
  int status = 0;
  /// Restarts so far, and when the next one is due (restart: on-failure).
  int restarts = 0;
  std::optional<Clock::time_point> restart_at;
  /// Failed, not required, and not restarted: the run goes on without it.
  bool given_up = false;
  Stream out, err;
  std::string state = "pending";
  double vt = 0.0;
  bool has_vt = false;
  std::string message;
  std::deque<std::string> tail;

  [[nodiscard]] std::string label() const {
    return (spec->component.empty() ? "process '" : "component '") + spec->name + "'";
  }
  /// Exited 0, or 3/4: completed with a result that is not valid (not a process failure).
  [[nodiscard]] bool exited_ok() const {
    return reaped && WIFEXITED(status) &&
           (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == kResultDegraded ||
            WEXITSTATUS(status) == kResultDiverged);
  }
};

// Everything the user sees, in one place, so that messages and the live table do not interleave.
class Console {
 public:
  Console(DisplayMode mode, std::string name) : mode_(mode), name_(std::move(name)) {
    if (mode_ == DisplayMode::automatic) {
      const char* term = std::getenv("TERM");
      const bool tty = ::isatty(STDOUT_FILENO) == 1 && !(term && std::string_view(term) == "dumb");
      mode_ = tty ? DisplayMode::live : DisplayMode::lines;
    }
  }

  // A launcher notice (run finished, stopping...): not in quiet mode.
  void info(const std::string& line) {
    if (mode_ == DisplayMode::quiet) return;
    erase();
    write_all(STDOUT_FILENO, "fbsched-launch: " + line + "\n");
  }

  void error(const std::string& line) {
    erase();
    write_all(STDERR_FILENO, "fbsched-launch: " + line + "\n");
  }

  // A process changed state: a line in Lines mode; the live table shows it anyway.
  void event(double wall, const Child& c) {
    if (mode_ != DisplayMode::lines) return;
    std::string s = "[" + fmt("%6.1f", wall) + "s] " + c.spec->name + " (pid " +
                    std::to_string(c.pid) + "): " + c.state;
    // After exit the last status message is stale; the exit status says it all.
    if (c.has_vt && !c.reaped) s += " t=" + fmt("%.3f", c.vt);
    if (!c.message.empty() && !c.reaped) s += "  " + printable(c.message);
    write_all(STDOUT_FILENO, s + "\n");
  }

  void tick(Clock::time_point now, double wall, const std::vector<Child>& children,
            bool force = false) {
    if (mode_ == DisplayMode::live) {
      if (!force && now - last_draw_ < kLiveInterval) return;
      last_draw_ = now;
      erase();
      winsize ws{};
      const std::size_t width = ::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0
                                    ? ws.ws_col
                                    : std::size_t{100};
      const auto lines = render_display(name_, wall, views(children), width - 1);
      std::string s;
      for (const auto& l : lines) s += "\x1b[2K" + l + "\n";
      write_all(STDOUT_FILENO, s);
      drawn_ = lines.size();
    } else if (mode_ == DisplayMode::lines) {
      if (now - last_draw_ < kProgressInterval) return;
      std::string s;
      bool moved = false;
      for (std::size_t i = 0; i < children.size(); ++i) {
        const Child& c = children[i];
        if (!c.has_vt) continue;
        if (last_vt_.size() < children.size()) last_vt_.resize(children.size(), -1.0);
        moved = moved || c.vt != last_vt_[i];
        last_vt_[i] = c.vt;
        s += (s.empty() ? "" : " | ") + c.spec->name + " " + c.state + " t=" + fmt("%.3f", c.vt);
      }
      if (!moved) return;
      last_draw_ = now;
      // Status text that changed (e.g. a fleet's aggregate) follows on its own lines.
      std::string details;
      if (last_msg_.size() < children.size()) last_msg_.resize(children.size());
      for (std::size_t i = 0; i < children.size(); ++i) {
        const Child& c = children[i];
        if (c.message.empty() || c.message == last_msg_[i]) continue;
        last_msg_[i] = c.message;
        details += "[" + fmt("%6.1f", wall) + "s]   " + c.spec->name + ": " + c.message + "\n";
      }
      write_all(STDOUT_FILENO, "[" + fmt("%6.1f", wall) + "s] progress: " + s + "\n" + details);
    }
  }

 private:
  static std::vector<ProcessView> views(const std::vector<Child>& children) {
    std::vector<ProcessView> v;
    v.reserve(children.size());
    for (const Child& c : children)
      v.push_back({c.spec->name, c.pid, c.spec->vendor, c.state, c.vt, c.has_vt, c.message});
    return v;
  }

  // Removes the live table so that a message can be printed above where it was.
  void erase() {
    if (drawn_ == 0) return;
    write_all(STDOUT_FILENO, "\x1b[" + std::to_string(drawn_) + "A\x1b[J");
    drawn_ = 0;
  }

  DisplayMode mode_;
  std::string name_;
  std::size_t drawn_ = 0;
  Clock::time_point last_draw_{};
  std::vector<double> last_vt_;
  std::vector<std::string> last_msg_;
};

// Blocks the signals the supervisor reads through a signalfd, and restores
// the caller's mask and dispositions afterwards.
class SignalScope {
 public:
  SignalScope() {
    sigemptyset(&set_);
    for (const int s : {SIGCHLD, SIGINT, SIGTERM, SIGHUP}) sigaddset(&set_, s);
    if (::sigprocmask(SIG_BLOCK, &set_, &old_mask_) != 0) throw_errno("sigprocmask");
    // An inherited SIG_IGN (e.g. `cmd &` in a script) would discard these before the signalfd sees
    // them.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    ::sigaction(SIGINT, &dfl, &old_int_);
    ::sigaction(SIGTERM, &dfl, &old_term_);
    // Writing to a closed terminal must give EPIPE, not kill the supervisor mid-cleanup.
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ign, &old_pipe_);
    fd_.reset(::signalfd(-1, &set_, SFD_CLOEXEC | SFD_NONBLOCK));
    if (!fd_.open()) throw_errno("signalfd");
    ::prctl(PR_GET_CHILD_SUBREAPER, &old_subreaper_);
    // Orphaned grandchildren come to us instead of init, so we can reap them.
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;
  ~SignalScope() {
    ::prctl(PR_SET_CHILD_SUBREAPER, old_subreaper_);
    fd_.reset();
    // Consume signals still pending, so that unblocking does not deliver a late SIGINT.
    const timespec zero{};
    while (::sigtimedwait(&set_, nullptr, &zero) > 0) {
    }
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
    ::sigaction(SIGPIPE, &old_pipe_, nullptr);
    ::sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
  }
  [[nodiscard]] int fd() const noexcept { return fd_.get(); }

 private:
  sigset_t set_{}, old_mask_{};
  struct sigaction old_int_ {
  }, old_term_{}, old_pipe_{};
  int old_subreaper_ = 0;
  Fd fd_;
};

class Supervisor {
 public:
  Supervisor(const Deployment& d, const SupervisorOptions& o)
      : d_(d), opt_(o), console_(o.display, d.name) {
    std::filesystem::create_directories(d_.out / "logs");
    children_.resize(d_.processes.size());
    for (std::size_t i = 0; i < d_.processes.size(); ++i) {
      Child& c = children_[i];
      c.spec = &d_.processes[i];
      c.log_path = log_file(d_, *c.spec);
      c.log.reset(::open(c.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
      if (!c.log.open()) throw_errno("cannot open " + c.log_path.string());
    }
  }

  Outcome run() {
    const SignalScope signals;
    t0_ = Clock::now();
    for (;;) {
      const auto now = Clock::now();
      if (!stopping_) {
        start_due(now);
        check_end(now);
      }
      if (stopping_) {
        refresh_groups();
        stop_the_last();
        if (finished()) break;
        if (!killed_ && now >= kill_at_) kill_all();
        if (killed_ && now >= kill_at_ + kReapLimit) {
          console_.error("some processes could not be reaped " +
                         std::to_string(seconds(kReapLimit)) + " s after SIGKILL; giving up");
          break;
        }
      }
      console_.tick(now, wall(now), children_);
      wait_events(now, signals.fd());
    }
    for (Child& c : children_) close_streams(c);
    console_.tick(Clock::now(), wall(Clock::now()), children_, true);
    if (ending_ == Ending::success && result_code_ != 0 &&
        !(result_code_ == kResultDegraded && opt_.accept_degraded)) {
      exit_code_ = result_code_;
      reason_ = result_reason_;
      console_.error(result_reason_);
    }
    return {ending_, exit_code_, reason_};
  }

 private:
  [[nodiscard]] double wall(Clock::time_point now) const { return seconds(now - t0_); }

  void start_due(Clock::time_point now) {
    for (Child& c : children_) {
      if (stopping_) return;
      if (!c.started && now >= t0_ + from_seconds(c.spec->start_delay)) start(c);
      if (c.restart_at && now >= *c.restart_at) restart(c);
      // The processes after one that must become ready wait for it.
      if (!c.spec->ready_line.empty() && !c.ready) return;
    }
  }

  // The same command again, its output appended to the same log.
  void restart(Child& c) {
    c.restart_at.reset();
    close_streams(c, false);
    ++c.restarts;
    write_log(c, "fbsched-launch: restart " + std::to_string(c.restarts) + " of " +
                     std::to_string(c.spec->restart_limit));
    c.reaped = c.group_alive = c.term_sent = c.killed = false;
    c.status = 0;
    c.has_vt = false;
    c.message.clear();
    c.tail.clear();
    start(c);
    if (c.started && !c.reaped)
      console_.info(c.label() + " restarted (pid " + std::to_string(c.pid) + ", restart " +
                    std::to_string(c.restarts) + " of " + std::to_string(c.spec->restart_limit) +
                    ")");
  }

  // A failed process that is restarted or may be left dead does not end the run.
  // Returns false when the run must end.
  bool tolerate_failure(Child& c, Clock::time_point now) {
    const ProcessSpec& p = *c.spec;
    // Whatever it left in its group goes with it: a restart must not meet an orphan.
    if (c.group_alive && ::kill(-c.pid, SIGKILL) != 0 && errno == ESRCH) c.group_alive = false;
    if (p.restart == Restart::on_failure && c.restarts < p.restart_limit) {
      const double wait =
          std::min(kMaxRestartBackoff, p.restart_backoff * std::pow(2.0, c.restarts));
      c.restart_at = now + from_seconds(wait);
      c.state = "restarting";
      console_.info("restarting " + c.label() + " in " + fmt("%g", wait) + " s (restart " +
                    std::to_string(c.restarts + 1) + " of " + std::to_string(p.restart_limit) +
                    ")");
      return true;
    }
    if (p.required) {
      if (p.restart == Restart::on_failure)
        console_.error(c.label() + ": no restart left (restart_limit " +
                       std::to_string(p.restart_limit) + ")");
      return false;
    }
    c.given_up = true;
    console_.info(c.label() + " is not required; the run goes on without it");
    return true;
  }

  void check_end(Clock::time_point now) {
    bool any_exit = false, exits_done = true, all_done = true;
    for (const Child& c : children_) {
      const bool done = c.exited_ok() || c.given_up;
      all_done = all_done && done;
      if (c.spec->until != Until::exit) continue;
      any_exit = true;
      exits_done = exits_done && done;
    }
    if ((any_exit && exits_done) || all_done) {
      begin_stop(Ending::success, "", 0);
      console_.info("run finished; stopping the servers");
    } else if (d_.timeout && now >= t0_ + from_seconds(*d_.timeout)) {
      const std::string why =
          "timeout: the run did not finish within " + fmt("%g", *d_.timeout) + " s";
      begin_stop(Ending::timeout, why, 1);
      console_.error(why + "; stopping everything");
    }
  }

  void start(Child& c) {
    c.started = true;
    const std::vector<std::string> args = command_line(d_, *c.spec);
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
      const std::string kv(*e);
      if (!c.spec->env.count(kv.substr(0, kv.find('=')))) env.push_back(kv);
    }
    for (const auto& [k, v] : c.spec->env) env.push_back(std::string(k).append("=").append(v));
    std::vector<char*> argv, envp;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    const bool search_path = c.spec->executable.find('/') == std::string::npos;

    int outp[2], errp[2], execp[2];
    if (::pipe2(outp, O_CLOEXEC) != 0) return start_failed(c, std::strerror(errno));
    if (::pipe2(errp, O_CLOEXEC) != 0) {
      const int e = errno;
      ::close(outp[0]);
      ::close(outp[1]);
      return start_failed(c, std::strerror(e));
    }
    // Tells the parent why exec failed; closes itself (CLOEXEC) when exec succeeds.
    if (::pipe2(execp, O_CLOEXEC) != 0) {
      const int e = errno;
      for (const int fd : {outp[0], outp[1], errp[0], errp[1]}) ::close(fd);
      return start_failed(c, std::strerror(e));
    }
    const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    const pid_t parent = ::getpid();

    const pid_t pid = ::fork();
    if (pid == 0) {
      // Child: async-signal-safe calls only until exec.
      ::setpgid(0, 0);
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);  // The launcher died before prctl took effect.
      if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
      ::dup2(outp[1], STDOUT_FILENO);
      ::dup2(errp[1], STDERR_FILENO);
      struct sigaction dfl {};
      dfl.sa_handler = SIG_DFL;
      for (const int s : {SIGPIPE, SIGINT, SIGTERM, SIGCHLD}) ::sigaction(s, &dfl, nullptr);
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      if (search_path) {
        ::execvpe(argv[0], argv.data(), envp.data());
      } else {
        ::execve(argv[0], argv.data(), envp.data());
      }
      const int e = errno;
      (void)!::write(execp[1], &e, sizeof e);
      ::_exit(127);
    }
    const int fork_errno = errno;
    for (const int fd : {outp[1], errp[1], execp[1], devnull})
      if (fd >= 0) ::close(fd);
    if (pid < 0) {
      for (const int fd : {outp[0], errp[0], execp[0]}) ::close(fd);
      return start_failed(c, std::string("fork: ") + std::strerror(fork_errno));
    }
    // Both sides call setpgid, so the group exists whichever runs first.
    ::setpgid(pid, pid);
    c.pid = pid;
    c.group_alive = true;
    c.state = "started";
    c.out.fd.reset(outp[0]);
    c.err.fd.reset(errp[0]);
    for (const int fd : {outp[0], errp[0]}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);

    int exec_errno = 0;
    ssize_t n;
    do {
      n = ::read(execp[0], &exec_errno, sizeof exec_errno);
    } while (n < 0 && errno == EINTR);
    ::close(execp[0]);
    if (n == static_cast<ssize_t>(sizeof exec_errno)) {
      int st = 0;
      while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
      }
      c.reaped = true;
      c.status = st;
      c.group_alive = false;
      return start_failed(
          c, "cannot execute " + c.spec->executable + ": " + std::strerror(exec_errno));
    }
    console_.event(wall(Clock::now()), c);
  }

  void start_failed(Child& c, const std::string& why) {
    c.state = "failed to start";
    const std::string msg = c.label() + ": " + why;
    write_log(c, "fbsched-launch: " + msg);
    console_.error(msg);
    begin_stop(Ending::process_failed, msg, 1);
  }

  void begin_stop(Ending ending, const std::string& reason, int code) {
    if (stopping_) return;
    stopping_ = true;
    ending_ = ending;
    reason_ = reason;
    exit_code_ = code;
    kill_at_ = Clock::now() + from_seconds(opt_.grace);
    for (Child& c : children_) {
      if (!c.started) c.state = "not started";
    }
    signal_groups(SIGTERM);
  }

  // A stop_last process (iox-roudi) gets its SIGTERM, and its own grace, once the others are gone.
  void stop_the_last() {
    for (const Child& c : children_)
      if (!c.spec->stop_last && c.started && !(c.reaped && !c.group_alive)) return;
    for (Child& c : children_)
      if (c.spec->stop_last && c.group_alive && !c.term_sent) {
        if (!c.reaped) c.term_sent = true;
        if (::kill(-c.pid, SIGTERM) != 0 && errno == ESRCH) c.group_alive = false;
        // iox-roudi takes seconds to release its shared memory on a loaded host.
        if (!killed_)
          kill_at_ = std::max(kill_at_, Clock::now() + from_seconds(std::max(opt_.grace, 10.0)));
      }
  }

  void kill_all() {
    killed_ = true;
    for (Child& c : children_) {
      if (c.started && !c.reaped) {
        c.killed = true;
        report_hang(c);
      }
    }
    signal_groups(SIGKILL);
  }

  // Where a process that ignored SIGTERM is blocked, before it is killed: each thread's system
  // call (console and log) and, with FBSCHED_LAUNCH_HANG_STACKS=1 and gdb installed, every
  // thread's stack (log only). A hang then leaves evidence, not only a SIGKILL.
  void report_hang(Child& c) {
    std::string text = c.label() + " (pid " + std::to_string(c.pid) + ") did not stop within " +
                       fmt("%g", opt_.grace) + " s of SIGTERM; sending SIGKILL";
    const auto threads = thread_states(c.pid);
    for (std::size_t i = 0; i < threads.size(); ++i)
      if (i < kHangThreads) text += "\n  | " + threads[i];
    if (threads.size() > kHangThreads)
      text += "\n  | ... " + std::to_string(threads.size() - kHangThreads) + " more threads in " +
              c.log_path.string();
    console_.error(text);
    write_log(c, "fbsched-launch: did not stop within " + fmt("%g", opt_.grace) +
                     " s of SIGTERM; its threads:");
    for (const auto& t : threads) write_log(c, "  " + t);
    const char* stacks = std::getenv("FBSCHED_LAUNCH_HANG_STACKS");
    if (stacks && std::string_view(stacks) == "1" && hang_stacks_++ < kHangStacks) {
      const std::string bt = gdb_stacks(c.pid, 24, 15.0);
      write_log(c, bt.empty() ? "fbsched-launch: no stacks (gdb missing or refused)"
                              : "fbsched-launch: gdb stacks:\n" + bt);
      if (!bt.empty()) console_.error("gdb stacks of " + c.label() + " in " + c.log_path.string());
    }
  }

  void signal_groups(int sig) {
    for (Child& c : children_) {
      if (!c.group_alive || (sig == SIGTERM && c.spec->stop_last)) continue;
      if (sig == SIGTERM && !c.reaped) c.term_sent = true;
      if (::kill(-c.pid, sig) != 0 && errno == ESRCH) c.group_alive = false;
    }
  }

  // A group outlives its leader while grandchildren remain in it.
  void refresh_groups() {
    for (Child& c : children_) {
      if (c.group_alive && c.reaped && ::kill(-c.pid, 0) != 0 && errno == ESRCH)
        c.group_alive = false;
    }
  }

  [[nodiscard]] bool finished() const {
    return std::all_of(children_.begin(), children_.end(),
                       [](const Child& c) { return !c.started || (c.reaped && !c.group_alive); });
  }

  void wait_events(Clock::time_point now, int sigfd) {
    std::vector<pollfd> fds{{sigfd, POLLIN, 0}};
    std::vector<std::pair<Child*, bool>> owners{{nullptr, false}};
    for (Child& c : children_) {
      if (c.out.fd.open()) {
        fds.push_back({c.out.fd.get(), POLLIN, 0});
        owners.emplace_back(&c, false);
      }
      if (c.err.fd.open()) {
        fds.push_back({c.err.fd.get(), POLLIN, 0});
        owners.emplace_back(&c, true);
      }
    }
    auto wake = now + kLiveInterval;
    if (stopping_) {
      wake = std::min(wake, now + std::chrono::milliseconds(50));
      if (!killed_) wake = std::min(wake, kill_at_);
    } else {
      for (const Child& c : children_) {
        if (!c.started) wake = std::min(wake, t0_ + from_seconds(c.spec->start_delay));
        if (!c.spec->ready_line.empty() && !c.ready) break;  // the rest wait for its line
      }
      for (const Child& c : children_)
        if (c.restart_at) wake = std::min(wake, *c.restart_at);
      if (d_.timeout) wake = std::min(wake, t0_ + from_seconds(*d_.timeout));
    }
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(wake - now).count();
    const int timeout = static_cast<int>(std::clamp<long long>(ms, 0, 1000));
    if (::poll(fds.data(), fds.size(), timeout) < 0) return;  // EINTR: just go round again
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (fds[i].revents == 0) continue;
      Child& c = *owners[i].first;
      drain(c, owners[i].second ? c.err : c.out, owners[i].second);
    }
    if (fds[0].revents & POLLIN) read_signals(sigfd);
  }

  void read_signals(int sigfd) {
    signalfd_siginfo si{};
    bool chld = false;
    while (::read(sigfd, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
      const int sig = static_cast<int>(si.ssi_signo);
      if (sig == SIGCHLD) {
        chld = true;
      } else if (!stopping_) {
        const std::string why = "got " + signal_name(sig);
        begin_stop(Ending::interrupted, why, 128 + sig);
        console_.error(why + "; stopping everything (again to kill at once)");
      } else if (!killed_) {
        // A second Ctrl-C means "now": skip the rest of the grace period.
        if (ending_ == Ending::success || ending_ == Ending::unclean_stop) {
          ending_ = Ending::interrupted;
          exit_code_ = 128 + sig;
          reason_ = "got " + signal_name(sig);
        }
        kill_at_ = Clock::now();
      }
    }
    // One SIGCHLD may stand for several exits; waitpid finds them all.
    if (chld) reap();
  }

  void reap() {
    for (;;) {
      int st = 0;
      const pid_t pid = ::waitpid(-1, &st, WNOHANG);
      if (pid <= 0) return;
      for (Child& c : children_)
        if (c.started && !c.reaped && c.pid == pid) on_exit(c, st);
      // Anything else was an orphaned grandchild handed to us as subreaper: reaped, nothing to
      // report.
    }
  }

  void on_exit(Child& c, int st) {
    c.reaped = true;
    c.status = st;
    drain(c, c.out, false);
    drain(c, c.err, true);
    const bool ok = WIFEXITED(st) && WEXITSTATUS(st) == 0;
    // Completed, but with a result that is not valid: remembered, not a failure.
    const bool invalid =
        WIFEXITED(st) && (WEXITSTATUS(st) == kResultDegraded || WEXITSTATUS(st) == kResultDiverged);
    if (invalid && WEXITSTATUS(st) > result_code_) {
      result_code_ = WEXITSTATUS(st);
      result_reason_ = c.label() + ": its result is " +
                       (result_code_ == kResultDiverged ? "diverged" : "degraded") + " (exit " +
                       std::to_string(result_code_) + ", see its log)";
    }
    const bool stopped_by_us = c.term_sent && WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM;
    c.state = WIFEXITED(st) ? "exited " + std::to_string(WEXITSTATUS(st))
                            : "killed by " + signal_name(WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    console_.event(wall(Clock::now()), c);
    const std::string what =
        c.label() + " (pid " + std::to_string(c.pid) + ") " + describe_wait_status(st);
    if (!stopping_) {
      if (ok || invalid) {
        if (c.spec->until == Until::stop)
          console_.info(c.label() + " exited 0 before the end of the run");
        return;
      }
      console_.error(what);
      report_tail(c);
      if (tolerate_failure(c, Clock::now())) return;
      begin_stop(Ending::process_failed, what, 1);
      std::size_t others = 0;
      for (const Child& o : children_) others += o.started && !o.reaped ? 1 : 0;
      if (others > 0)
        console_.info("stopping the " + std::to_string(others) + " other process(es)");
      return;
    }
    if (ending_ == Ending::success && !ok && !invalid && !stopped_by_us) {
      const std::string why = c.label() + " did not stop cleanly: " + describe_wait_status(st) +
                              (c.killed ? " after the grace period" : "");
      console_.error(why);
      report_tail(c);
      ending_ = Ending::unclean_stop;
      exit_code_ = 1;
      reason_ = why;
    }
  }

  void report_tail(const Child& c) {
    if (c.tail.empty()) {
      console_.error("(no output; log: " + c.log_path.string() + ")");
      return;
    }
    std::string s = "last lines of " + c.log_path.string() + ":";
    for (const auto& l : c.tail) s += "\n  | " + printable(l);
    console_.error(s);
  }

  void drain(Child& c, Stream& s, bool is_err) {
    if (!s.fd.open()) return;
    char buf[8192];
    for (;;) {
      const ssize_t n = ::read(s.fd.get(), buf, sizeof buf);
      if (n > 0) {
        s.buf.append(buf, static_cast<std::size_t>(n));
        split_lines(c, s, is_err);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      // EOF (or an error): the last partial line still counts.
      if (!s.buf.empty()) line(c, std::exchange(s.buf, {}), is_err);
      s.fd.reset();
      return;
    }
  }

  void split_lines(Child& c, Stream& s, bool is_err) {
    std::size_t start = 0;
    for (std::size_t nl; (nl = s.buf.find('\n', start)) != std::string::npos; start = nl + 1)
      line(c, s.buf.substr(start, nl - start), is_err);
    s.buf.erase(0, start);
    if (s.buf.size() > kMaxLine) line(c, std::exchange(s.buf, {}), is_err);
  }

  void close_streams(Child& c, bool close_log = true) {
    drain(c, c.out, false);
    drain(c, c.err, true);
    for (auto [s, is_err] : {std::pair{&c.out, false}, std::pair{&c.err, true}}) {
      if (!s->buf.empty()) line(c, std::exchange(s->buf, {}), is_err);
      s->fd.reset();
    }
    if (close_log) c.log.reset();
  }

  void write_log(Child& c, const std::string& l) {
    if (c.log.open()) write_all(c.log.get(), l + "\n");
  }

  void line(Child& c, std::string l, bool is_err) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    write_log(c, l);
    if (!c.ready && !c.spec->ready_line.empty() &&
        l.find(c.spec->ready_line) != std::string::npos) {
      c.ready = true;
      c.state = "ready";
      console_.event(wall(Clock::now()), c);
    }
    c.tail.push_back(l);
    if (c.tail.size() > kTailLines) c.tail.pop_front();
    if (is_err) return;  // The protocol is on stdout only.
    if (isolation_note(c, l)) return;
    const auto st = parse_status(l);
    if (!st) return;
    const std::string state(to_string(st->state));
    const bool changed = state != c.state;
    if (!c.reaped) c.state = state;  // After exit, the exit status is the state.
    c.vt = st->virtual_time;
    c.has_vt = true;
    c.message = st->message;
    if (changed && !c.reaped) console_.event(wall(Clock::now()), c);
  }

  // Run isolation (issue 10): a component that ignored samples of another run
  // says so with `@ignored ...`; the launcher repeats it.
  bool isolation_note(const Child& c, const std::string& l) {
    static constexpr std::string_view kTag = "@ignored ";
    if (l.compare(0, kTag.size(), kTag) != 0) return false;
    console_.error("warning: " + c.label() + " ignored " + l.substr(kTag.size()) + " (run " +
                   d_.run_id + ")");
    return true;
  }

  const Deployment& d_;
  SupervisorOptions opt_;
  Console console_;
  std::vector<Child> children_;
  Clock::time_point t0_{}, kill_at_{};
  bool stopping_ = false, killed_ = false;
  int hang_stacks_ = 0;  // gdb stacks taken so far (report_hang)
  Ending ending_ = Ending::success;
  int exit_code_ = 0;
  int result_code_ = 0;  // the worst of kResultDegraded / kResultDiverged seen
  std::string result_reason_;
  std::string reason_;
};

}  // namespace

std::string describe_wait_status(int st) {
  if (WIFEXITED(st)) return "exited with status " + std::to_string(WEXITSTATUS(st));
  if (WIFSIGNALED(st)) {
    const int sig = WTERMSIG(st);
    const char* desc = ::sigdescr_np(sig);
    return "was killed by signal " + std::to_string(sig) + " (" + (desc ? desc : "unknown") + ")" +
           (WCOREDUMP(st) ? ", core dumped" : "");
  }
  return "ended with wait status " + std::to_string(st);
}

std::vector<std::string> render_display(const std::string& deployment, double wall,
                                        const std::vector<ProcessView>& rows, std::size_t width) {
  std::size_t name_w = 4;
  for (const auto& r : rows) name_w = std::max(name_w, r.name.size());
  std::vector<std::string> out;
  out.push_back(cut("fbsched-launch " + printable(deployment) + "   wall " + fmt("%.1f", wall) +
                        " s   (Ctrl-C stops the run)",
                    width));
  out.push_back(cut(pad("NAME", name_w) + " " + pad("PID", 7) + " " + pad("VENDOR", 10) + " " +
                        pad("STATE", 16) + " " + pad("VTIME", 9) + " MESSAGE",
                    width));
  for (const auto& r : rows) {
    const std::string pid = r.pid > 0 ? std::to_string(r.pid) : "-";
    const std::string vt = r.has_time ? fmt("%.3f", r.virtual_time) : "-";
    out.push_back(cut(pad(r.name, name_w) + " " + pad(pid, 7) + " " + pad(r.vendor, 10) + " " +
                          pad(printable(r.state), 16) + " " + pad(vt, 9) + " " +
                          printable(r.message),
                      width));
  }
  return out;
}

Outcome supervise(const Deployment& d, const SupervisorOptions& options) {
  return Supervisor(d, options).run();
}

}  // namespace fbsched::launch
