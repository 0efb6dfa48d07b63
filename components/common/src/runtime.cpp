#include "fbsched/component/runtime.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>

namespace fbsched::component {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A launcher that goes away closes our stdout: do not die of SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
}
bool stop_requested() noexcept {
  return g_stop.load();
}
void request_stop() noexcept {
  g_stop.store(true);
}

std::int64_t wall_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

const char* to_string(msg::ComponentState s) noexcept {
  switch (s) {
    case msg::ComponentState::starting:
      return "starting";
    case msg::ComponentState::ready:
      return "ready";
    case msg::ComponentState::running:
      return "running";
    case msg::ComponentState::degraded:
      return "degraded";
    case msg::ComponentState::stopping:
      return "stopping";
    case msg::ComponentState::stopped:
      return "stopped";
    case msg::ComponentState::failed:
      return "failed";
  }
  return "?";
}

StatusReporter::StatusReporter(transport::Participant& p, std::string id, msg::ComponentKind kind)
    : id_(std::move(id)),
      kind_(kind),
      status_(p.create_writer<msg::ComponentStatus>(transport::topics::component_status)),
      heartbeat_(p.create_writer<msg::Heartbeat>(transport::topics::heartbeat)) {
  thread_ = std::thread([this] { beat(); });
}

StatusReporter::~StatusReporter() {
  {
    const std::lock_guard lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void StatusReporter::set(msg::ComponentState state, double virtual_time, const std::string& text) {
  state_ = state;
  virtual_time_ = virtual_time;
  std::printf("@status %s %.6f %s\n", to_string(state), virtual_time, text.c_str());
  std::fflush(stdout);
  msg::ComponentStatus s;
  s.component_id = id_.substr(0, msg::kMaxName);
  s.kind = kind_;
  s.state = state;
  s.virtual_time = virtual_time;
  s.wall_ns = wall_ns();
  s.message = text.substr(0, msg::kMaxText);
  (void)status_.write(s);
}

void StatusReporter::progress(double virtual_time, const std::string& text) {
  virtual_time_ = virtual_time;
  const std::int64_t now = wall_ns();
  if (now - last_print_ < 100'000'000) return;
  last_print_ = now;
  std::printf("@status %s %.6f %s\n", to_string(state_.load()), virtual_time, text.c_str());
  std::fflush(stdout);
}

void StatusReporter::beat() {
  std::uint64_t count = 0;
  std::unique_lock lock(mutex_);
  while (!done_) {
    msg::Heartbeat hb;
    hb.component_id = id_.substr(0, msg::kMaxName);
    hb.kind = kind_;
    hb.count = ++count;
    hb.virtual_time = virtual_time_.load();
    hb.wall_ns = wall_ns();
    lock.unlock();
    (void)heartbeat_.write(hb);
    lock.lock();
    wake_.wait_for(lock, std::chrono::milliseconds(200), [this] { return done_; });
  }
}

config::Scenario RunOptions::load() const {
  config::Scenario sc = config::load_scenario(scenario);
  if (policy) sc.scheduler.policy.name = *policy;
  if (noise) sc.utilisation_noise = *noise;
  if (seed) sc.seed = *seed;
  if (duration) sc.duration = *duration;
  return sc;
}

RunOptions run_options(const Args& a) {
  RunOptions o;
  const auto s = a.get("--scenario");
  if (!s) throw UsageError("--scenario is required");
  o.scenario = *s;
  o.policy = a.get("--policy");
  o.noise = a.number("--noise", 0.0, 1.0);
  o.seed = a.uint("--seed");
  o.duration = a.number("--duration", 1e-3, 1e6);
  return o;
}

transport::Participant make_participant(const Args& a, const std::string& name) {
  std::vector<std::string> targs;
  for (const char* k : {"--dds-vendor", "--dds-domain", "--qos-file"})
    if (auto v = a.get(k)) {
      targs.push_back(k);
      targs.push_back(*v);
    }
  const auto t = transport::extract_transport_args(targs);
  return transport::Participant(transport::participant_options(t, std::nullopt, name));
}

bool logger_in_state(transport::Reader<msg::ComponentStatus>& statuses,
                     std::initializer_list<msg::ComponentState> states) {
  std::vector<transport::Sample<msg::ComponentStatus>> got;
  statuses.take(got);
  for (const auto& s : got)
    if (s.info.valid_data && s.data.kind == msg::ComponentKind::logger &&
        std::find(states.begin(), states.end(), s.data.state) != states.end())
      return true;
  return false;
}

bool wait_for_logger_done(transport::Reader<msg::ComponentStatus>& statuses,
                          std::chrono::duration<double> timeout) {
  return wait_until(
      [&] {
        return logger_in_state(statuses,
                               {msg::ComponentState::stopped, msg::ComponentState::failed});
      },
      timeout);
}

std::vector<std::string> component_options(std::initializer_list<const char*> extra) {
  auto names = kRunOptionNames;
  names.insert(names.end(), kTransportOptionNames.begin(), kTransportOptionNames.end());
  names.insert(names.end(), extra.begin(), extra.end());
  return names;
}

int guarded_main(const char* program, const char* usage, int argc, char** argv,
                 int (*body)(const std::vector<std::string>& args)) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      return 0;
    }
  try {
    install_stop_handlers();
    return body(args);
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n" << usage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    std::printf("@status failed 0 %s\n", e.what());
    std::fflush(stdout);
    return 1;
  }
}

}  // namespace fbsched::component
