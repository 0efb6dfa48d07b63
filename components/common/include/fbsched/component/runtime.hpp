#pragma once
// What every distributed component shares: stop signals, the wall clock,
// lifecycle status (stdout `@status` lines for fbsched-launch, plus the
// ComponentStatus and Heartbeat topics), and the scenario overrides that all
// components of one run must agree on.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fbsched/component/args.hpp"
#include "fbsched/config/scenario.hpp"
#include "fbsched/msg/messages.hpp"
#include "fbsched/transport/transport.hpp"

namespace fbsched::component {

/// SIGINT / SIGTERM set a flag that every component loop polls.
void install_stop_handlers();
[[nodiscard]] bool stop_requested() noexcept;
/// For tests and for components that end themselves.
void request_stop() noexcept;

/// CLOCK_MONOTONIC in nanoseconds (comparable across processes on one host).
[[nodiscard]] std::int64_t wall_ns() noexcept;

[[nodiscard]] const char* to_string(msg::ComponentState s) noexcept;

/// Publishes this component's lifecycle and a heartbeat every 200 ms, and
/// prints `@status <state> <virtual time> [text]` on stdout for the launcher.
class StatusReporter {
 public:
  StatusReporter(transport::Participant& p, std::string id, msg::ComponentKind kind);
  ~StatusReporter();
  StatusReporter(const StatusReporter&) = delete;
  StatusReporter& operator=(const StatusReporter&) = delete;

  void set(msg::ComponentState state, double virtual_time, const std::string& text = {});
  /// Records progress; prints a `running` line at most every 100 ms of wall time.
  void progress(double virtual_time, const std::string& text = {});
  [[nodiscard]] const std::string& id() const noexcept { return id_; }

 private:
  void beat();
  std::string id_;
  msg::ComponentKind kind_;
  transport::Writer<msg::ComponentStatus> status_;
  transport::Writer<msg::Heartbeat> heartbeat_;
  std::atomic<double> virtual_time_{0.0};
  std::atomic<msg::ComponentState> state_{msg::ComponentState::starting};
  std::int64_t last_print_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

/// Writes samples from its own thread, so a slow reader (or a slow vendor
/// pairing) never holds up the caller's loop. flush() waits until every
/// queued sample has been written and returns the first error, if any.
template <class T>
class AsyncWriter {
 public:
  explicit AsyncWriter(transport::Writer<T> w)
      : writer_(std::move(w)), thread_([this] { loop(); }) {}
  ~AsyncWriter() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  AsyncWriter(const AsyncWriter&) = delete;
  AsyncWriter& operator=(const AsyncWriter&) = delete;

  void push(T sample) {
    {
      const std::lock_guard lock(mutex_);
      queue_.push_back(std::move(sample));
    }
    wake_.notify_all();
  }
  /// Waits for the queue to drain; then the writer's acknowledgments.
  transport::Status flush(transport::Duration ack_timeout) {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [this] { return queue_.empty() && !busy_; });
    if (!error_.ok()) return error_;
    lock.unlock();
    return writer_.wait_for_acknowledgments(ack_timeout);
  }
  [[nodiscard]] transport::Writer<T>& writer() noexcept { return writer_; }
  [[nodiscard]] std::int32_t matched_count() const noexcept { return writer_.matched_count(); }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return done_ || !queue_.empty(); });
      if (queue_.empty() && done_) return;
      std::vector<T> batch;
      batch.swap(queue_);
      busy_ = true;
      lock.unlock();
      for (const auto& s : batch)
        if (auto st = writer_.write(s); !st) {
          const std::lock_guard l(mutex_);
          if (error_.ok()) error_ = st;
        }
      lock.lock();
      busy_ = false;
      idle_.notify_all();
    }
  }
  transport::Writer<T> writer_;
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::vector<T> queue_;
  bool busy_ = false, done_ = false;
  transport::Status error_;
  std::thread thread_;
};

/// The options that decide a run's numbers. Every component of a deployment
/// is given the same ones, so the plant, executor, scheduler and logger agree.
struct RunOptions {
  std::filesystem::path scenario;
  std::optional<std::string> policy;
  std::optional<double> noise;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  /// Scenario with the overrides applied. Throws config::ConfigError.
  [[nodiscard]] config::Scenario load() const;
};

/// Options every component takes: `--scenario`, `--policy`, `--noise`, `--seed`, `--duration`.
inline const std::vector<std::string> kRunOptionNames{"--scenario", "--policy", "--noise", "--seed",
                                                      "--duration"};
/// The transport options fbsched-launch appends: `--dds-vendor`, `--dds-domain`, `--qos-file`,
/// `--id`.
inline const std::vector<std::string> kTransportOptionNames{"--dds-vendor", "--dds-domain",
                                                            "--qos-file", "--id"};

[[nodiscard]] RunOptions run_options(const Args& a);

/// Builds a participant from the transport options (see transport::participant_options).
[[nodiscard]] transport::Participant make_participant(const Args& a, const std::string& name);

/// Waits until `pred` is true or `timeout` passes or a stop is requested;
/// polls every millisecond. Returns pred().
template <typename Pred>
bool wait_until(Pred pred, std::chrono::duration<double> timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (stop_requested() || std::chrono::steady_clock::now() >= until) return pred();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

/// Takes the status samples waiting on `statuses`; true if one of them is a
/// logger in one of `states`.
bool logger_in_state(transport::Reader<msg::ComponentStatus>& statuses,
                     std::initializer_list<msg::ComponentState> states);

/// Waits until the logger reports `stopped` (or `failed`) on the status topic:
/// proof that it has every trace sample, so our writers may go. Returns false
/// on timeout or a stop request.
bool wait_for_logger_done(transport::Reader<msg::ComponentStatus>& statuses,
                          std::chrono::duration<double> timeout);

/// kRunOptionNames + kTransportOptionNames + `extra`: the options a component's main accepts.
[[nodiscard]] std::vector<std::string> component_options(std::initializer_list<const char*> extra);

/// Runs a component's main: parses, runs `body`, and maps exceptions to exit
/// codes with a one-line message on stderr (2 usage, 1 failure).
int guarded_main(const char* program, const char* usage, int argc, char** argv,
                 int (*body)(const std::vector<std::string>& args));

}  // namespace fbsched::component
