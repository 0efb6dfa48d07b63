#include "fbsched/component/scheduler.hpp"

#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

#include "fbsched/component/policies.hpp"
#include "fbsched/component/realtime.hpp"

namespace fbsched::component {
namespace {

struct PerExecutor {
  std::unique_ptr<sched::Policy> policy;
  std::uint64_t last_seq = 0;                               // wire seq of the last report answered
  std::int64_t last_wall = 0;                               // its sender's clock
  std::map<std::uint64_t, msg::UtilisationReport> waiting;  // reports awaiting truth
  std::map<std::uint64_t, msg::TrueExecutionTimes> truth;   // truth awaiting reports
};

}  // namespace

int run_scheduler(const SchedulerOptions& opt, transport::Participant& participant,
                  const std::string& id) {
  const config::Scenario sc = opt.run.load();
  const auto registry = policy_registry();
  const sched::PolicySpec spec = sc.scheduler.policy;
  auto probe = registry.create(spec);  // fails early on an unknown policy or a bad table
  const bool needs_truth = probe->needs_truth();

  StatusReporter status(participant, id, msg::ComponentKind::scheduler);
  auto reports =
      participant.create_reader<msg::UtilisationReport>(transport::topics::utilisation_report);
  std::optional<transport::Reader<msg::TrueExecutionTimes>> truths;
  if (needs_truth)
    truths.emplace(participant.create_reader<msg::TrueExecutionTimes>(
        transport::topics::true_execution_times));
  auto commands = participant.create_writer<msg::PeriodCommand>(transport::topics::period_command);
  status.set(msg::ComponentState::ready, 0.0, "policy " + spec.name);

  std::map<std::uint32_t, PerExecutor> executors;
  const auto executor = [&](std::uint32_t e) -> PerExecutor& {
    auto& x = executors[e];
    if (!x.policy) x.policy = registry.create(spec);
    return x;
  };
  std::vector<double> next;
  std::uint64_t decisions = 0;
  double last_time = 0.0;
  // Fleet-wide status, once a second: executors heard from in the last
  // second, decisions per second, and the scheduler's own share of the
  // latency (report sent -> command sent).
  std::int64_t window_start = wall_ns();
  std::uint64_t window_decisions = 0;
  std::vector<double> window_latency;
  std::string aggregate;
  const auto report_status = [&] {
    const std::int64_t now = wall_ns();
    if (now - window_start < 1'000'000'000) return;
    std::size_t alive = 0;
    for (const auto& [e, x] : executors) alive += now - x.last_wall < 1'000'000'000 ? 1 : 0;
    char text[200];
    std::snprintf(
        text, sizeof text,
        "%zu executors alive, %.0f decisions/s, report to command p50 %.0f us p99 %.0f us, %llu "
        "decisions",
        alive,
        static_cast<double>(window_decisions) / (static_cast<double>(now - window_start) * 1e-9),
        percentile(window_latency, 50) * 1e6, percentile(window_latency, 99) * 1e6,
        static_cast<unsigned long long>(decisions));
    aggregate = text;
    window_start = now;
    window_decisions = 0;
    window_latency.clear();
  };
  const auto answer = [&](std::uint32_t e, PerExecutor& x, const msg::UtilisationReport& r,
                          const msg::TrueExecutionTimes* t) {
    sched::Observation obs;
    obs.seq = r.seq - 1;
    obs.time = r.virtual_time;
    obs.measured_utilisation = r.measured_utilisation;
    obs.periods = r.periods;
    sched::Truth truth;
    if (t != nullptr) {
      truth.control_exec = t->execution_times;
      truth.others_utilisation = t->others_utilisation;
      obs.truth = &truth;
    }
    next.assign(r.periods.size(), 0.0);
    x.policy->decide(obs, next);
    msg::PeriodCommand c;
    c.executor_id = e;
    c.seq = r.seq;
    c.periods = next;
    c.eta = r.periods.empty() || r.periods[0] == 0.0 ? 1.0 : next[0] / r.periods[0];
    c.report_wall_ns = r.wall_ns;
    c.wall_ns = wall_ns();
    c.policy = spec.name.substr(0, msg::kMaxName);
    if (auto st = commands.write(c); !st)
      throw std::runtime_error("period command: " + st.message());
    x.last_seq = r.seq;
    x.last_wall = std::max(x.last_wall, r.wall_ns);
    ++decisions;
    ++window_decisions;
    if (r.wall_ns > 0) window_latency.push_back(static_cast<double>(c.wall_ns - r.wall_ns) * 1e-9);
    last_time = r.virtual_time;
    // Progress (virtual time) at most every 100 ms; the aggregate changes once a second.
    status.progress(last_time,
                    aggregate.empty() ? std::to_string(decisions) + " decisions" : aggregate);
  };

  std::vector<transport::Sample<msg::UtilisationReport>> rbuf;
  std::vector<transport::Sample<msg::TrueExecutionTimes>> tbuf;
  bool running = false;
  while (!stop_requested() && (opt.max_decisions == 0 || decisions < opt.max_decisions)) {
    report_status();
    (void)reports.wait_for_data(std::chrono::milliseconds(20));
    if (truths) {
      tbuf.clear();
      truths->take(tbuf);
      for (auto& s : tbuf)
        if (s.info.valid_data) executor(s.data.executor_id).truth[s.data.seq] = std::move(s.data);
    }
    rbuf.clear();
    reports.take(rbuf);
    for (auto& s : rbuf) {
      if (!s.info.valid_data) continue;
      if (!running) {
        status.set(msg::ComponentState::running, s.data.virtual_time);
        running = true;
      }
      if (s.data.seq == 0) {  // an executor's start-up probe: echo it, decide nothing
        msg::PeriodCommand c;
        c.executor_id = s.data.executor_id;
        c.periods = s.data.periods;
        c.report_wall_ns = s.data.wall_ns;
        c.wall_ns = wall_ns();
        c.policy = spec.name.substr(0, msg::kMaxName);
        if (auto st = commands.write(c); !st)
          throw std::runtime_error("probe answer: " + st.message());
        continue;
      }
      auto& x = executor(s.data.executor_id);
      if (s.data.seq <= x.last_seq) {
        // An older seq sent later is a new run of that executor (restarted);
        // sent earlier, it is a replay (transient-local) or a duplicate.
        if (s.data.wall_ns <= x.last_wall) continue;
        x.policy->reset();
        x.waiting.clear();
      }
      x.last_wall = s.data.wall_ns;
      if (needs_truth)
        x.waiting[s.data.seq] = std::move(s.data);
      else
        answer(s.data.executor_id, x, s.data, nullptr);
    }
    // The ideal policy answers a report once its true execution times are in.
    // (Only then: walking every executor per loop costs 12 % of a core at 1000.)
    if (needs_truth)
      for (auto& [e, x] : executors)
        for (auto it = x.waiting.begin(); it != x.waiting.end();) {
          const auto t = x.truth.find(it->first);
          if (t == x.truth.end()) {
            ++it;
            continue;
          }
          answer(e, x, it->second, &t->second);
          x.truth.erase(x.truth.begin(), std::next(t));
          it = x.waiting.erase(it);
        }
  }
  status.set(msg::ComponentState::stopped, last_time, std::to_string(decisions) + " decisions");
  return 0;
}

}  // namespace fbsched::component
