// SPDX-License-Identifier: Apache-2.0
#pragma once
// Helpers for the launcher tests: run fbsched-launch as a child, wait with a
// deadline, read pid files, and check that processes are gone.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fbsched::launch::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    path_ =
        fs::temp_directory_path() / ("fbsched-launch-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Orphans of a launcher killed with SIGKILL are re-parented to this process
// (a subreaper), so reap_orphans() can collect them instead of init.
inline void become_subreaper() {
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
}

inline void reap_orphans() {
  int st = 0;
  while (::waitpid(-1, &st, WNOHANG) > 0) {
  }
}

// fbsched-launch running as a child of the test, stdout/stderr into files.
class Launcher {
 public:
  Launcher(const fs::path& dir, const std::vector<std::string>& args)
      : out_(dir / "launch.out"), err_(dir / "launch.err") {
    std::vector<std::string> argv{FBSCHED_LAUNCH_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (auto& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    start_ = std::chrono::steady_clock::now();
    pid_ = ::fork();
    if (pid_ == 0) {
      if (!std::freopen(out_.c_str(), "w", stdout) || !std::freopen(err_.c_str(), "w", stderr))
        ::_exit(126);
      ::execv(cargv[0], cargv.data());
      ::_exit(127);
    }
  }
  Launcher(const Launcher&) = delete;
  Launcher& operator=(const Launcher&) = delete;
  // Reaps on every path, also when an assertion failed half-way.
  ~Launcher() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }

  [[nodiscard]] pid_t pid() const { return pid_; }

  // Waits for the launcher's exit; kills it and returns -1 after `limit`.
  int wait(std::chrono::milliseconds limit = 15000ms) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    for (;;) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        done_ = true;
        elapsed_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        if (WIFEXITED(st)) return WEXITSTATUS(st);
        return 1000 + WTERMSIG(st);  // so a signal death never looks like an exit code
      }
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "fbsched-launch did not finish within " << limit.count()
                      << " ms\nstderr:\n"
                      << err();
        return -1;
      }
      std::this_thread::sleep_for(10ms);
    }
  }

  [[nodiscard]] double elapsed() const { return elapsed_; }
  [[nodiscard]] std::string out() const { return slurp(out_); }
  [[nodiscard]] std::string err() const { return slurp(err_); }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  bool done_ = false;
  std::chrono::steady_clock::time_point start_;
  double elapsed_ = 0.0;
};

// Waits until `file` holds at least `n` pids (one per line).
inline std::vector<pid_t> wait_pids(const fs::path& file, std::size_t n,
                                    std::chrono::milliseconds limit = 5000ms) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (;;) {
    std::vector<pid_t> pids;
    const std::string s = slurp(file);
    std::istringstream in(s);
    for (std::string l; std::getline(in, l);)
      if (!l.empty()) pids.push_back(static_cast<pid_t>(std::stol(l)));
    if (pids.size() >= n || std::chrono::steady_clock::now() > deadline) return pids;
    std::this_thread::sleep_for(10ms);
  }
}

inline bool is_gone(pid_t pid) {
  return ::kill(pid, 0) != 0 && errno == ESRCH;
}

// Every pid must be gone (not even a zombie). With reap, orphans handed to
// this process are reaped first, for the case where the launcher itself was killed.
inline void expect_gone(const std::vector<pid_t>& pids, bool reap = false,
                        std::chrono::milliseconds limit = 3000ms) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (const pid_t pid : pids) {
    for (;;) {
      if (reap) reap_orphans();
      if (is_gone(pid)) break;
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "process " << pid << " is still there";
        ::kill(pid, SIGKILL);  // do not leave it behind for the next test
        break;
      }
      std::this_thread::sleep_for(10ms);
    }
  }
}

}  // namespace fbsched::launch::test
