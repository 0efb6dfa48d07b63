// SPDX-License-Identifier: Apache-2.0
// fbsched-test-child: a stand-in component for the launcher tests, scripted by its arguments.
//
//   fbsched-test-child ACTION... [--dds-vendor V --domain N --id NAME]
//
// Actions run in order:
//   pidfile PATH          append this process's pid to PATH (one line)
//   status STATE VT MSG   print "@status STATE VT MSG" ("-" for no message)
//   say TEXT | err TEXT   print a line on stdout | stderr
//   noeol TEXT            print TEXT on stdout without a newline
//   flood N               print N numbered lines on stdout
//   sleep S               sleep S seconds (SIGTERM cuts it short)
//   wait                  sleep until SIGTERM
//   exit N                exit with status N
//   crash                 abort() (SIGABRT)
//   ignore-term           ignore SIGTERM from now on
//   term-exit N           on SIGTERM, exit with status N (default 0)
//   grandchild PATH       fork a grandchild in this process group that writes its pid to PATH and
//   waits grandchild-stubborn PATH   the same, but the grandchild ignores SIGTERM dump PATH write
//   argv and $FBSCHED_TEST_VAR to PATH copy SRC DST          copy a file (stands in for a component
//   writing its results)
// With no `exit`, the child exits 0 after the last action.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

volatile sig_atomic_t g_term = 0;
int g_term_exit = 0;

void on_term(int) {
  g_term = 1;
}

void append_pid(const std::string& path) {
  const std::string line = std::to_string(::getpid()) + "\n";
  // One write with O_APPEND, so a reader never sees half a pid.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return;
  (void)!::write(fd, line.data(), line.size());
  ::close(fd);
}

// Stops the way the contract asks: status, flush, exit.
[[noreturn]] void stop_now() {
  std::printf("@status stopping 0 got SIGTERM\n@status stopped 0\n");
  std::fflush(stdout);
  std::_Exit(g_term_exit);
}

void nap(double seconds) {
  timespec ts{
      static_cast<time_t>(seconds),
      static_cast<long>((seconds - static_cast<double>(static_cast<time_t>(seconds))) * 1e9)};
  while (!g_term && ::nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
  if (g_term) stop_now();
}

[[noreturn]] void grandchild(const std::string& pidfile, bool stubborn) {
  if (stubborn)
    ::signal(SIGTERM, SIG_IGN);
  else
    ::signal(SIGTERM, SIG_DFL);
  append_pid(pidfile);
  for (;;) ::pause();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  struct sigaction sa {};
  sa.sa_handler = on_term;
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGINT, &sa, nullptr);

  // need(first, n): the action before `first` takes n arguments.
  const auto need = [&](std::size_t first, std::size_t n) {
    if (first + n > a.size()) {
      std::fprintf(stderr, "fbsched-test-child: '%s' needs %zu argument(s)\n", a[first - 1].c_str(),
                   n);
      std::exit(64);
    }
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string& w = a[i];
    if (w.rfind("--", 0) == 0) {  // fbsched arguments from the launcher: accepted, ignored
      ++i;
      continue;
    }
    if (w == "pidfile") {
      need(i + 1, 1);
      append_pid(a[++i]);
    } else if (w == "status") {
      need(i + 1, 3);
      const std::string msg = a[i + 3] == "-" ? "" : " " + a[i + 3];
      std::printf("@status %s %s%s\n", a[i + 1].c_str(), a[i + 2].c_str(), msg.c_str());
      i += 3;
    } else if (w == "say") {
      need(i + 1, 1);
      std::printf("%s\n", a[++i].c_str());
    } else if (w == "err") {
      need(i + 1, 1);
      std::fprintf(stderr, "%s\n", a[++i].c_str());
    } else if (w == "noeol") {
      need(i + 1, 1);
      std::printf("%s", a[++i].c_str());
    } else if (w == "flood") {
      need(i + 1, 1);
      const long n = std::atol(a[++i].c_str());
      for (long k = 0; k < n; ++k) std::printf("line %ld of a long log\n", k);
    } else if (w == "sleep") {
      need(i + 1, 1);
      std::fflush(nullptr);
      nap(std::atof(a[++i].c_str()));
    } else if (w == "wait") {
      std::fflush(nullptr);
      for (;;) nap(3600.0);
    } else if (w == "exit") {
      need(i + 1, 1);
      std::fflush(nullptr);
      return std::atoi(a[++i].c_str());
    } else if (w == "crash") {
      std::fflush(nullptr);
      std::abort();
    } else if (w == "ignore-term") {
      ::signal(SIGTERM, SIG_IGN);
    } else if (w == "term-exit") {
      need(i + 1, 1);
      g_term_exit = std::atoi(a[++i].c_str());
    } else if (w == "grandchild" || w == "grandchild-stubborn") {
      need(i + 1, 1);
      const std::string path = a[++i];
      std::fflush(nullptr);
      if (::fork() == 0) grandchild(path, w == "grandchild-stubborn");
    } else if (w == "dump") {
      need(i + 1, 1);
      std::ofstream out(a[++i]);
      for (int k = 0; k < argc; ++k) out << argv[k] << "\n";
      const char* v = std::getenv("FBSCHED_TEST_VAR");
      out << "FBSCHED_TEST_VAR=" << (v ? v : "(unset)") << "\n";
    } else if (w == "copy") {
      need(i + 1, 2);
      std::filesystem::copy_file(a[i + 1], a[i + 2],
                                 std::filesystem::copy_options::overwrite_existing);
      i += 2;
    } else {
      std::fprintf(stderr, "fbsched-test-child: unknown action '%s'\n", w.c_str());
      return 64;
    }
    std::fflush(nullptr);
    if (g_term) stop_now();
  }
  return 0;
}
