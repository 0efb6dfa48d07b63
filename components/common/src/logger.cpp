#include "fbsched/component/logger.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include "fbsched/component/policies.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sim/simulate.hpp"

namespace fbsched::component {
namespace {

std::string csv_text(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n') c = ';';
  return s;
}

}  // namespace

int run_logger(const LoggerOptions& opt, transport::Participant& participant,
               const std::string& id) {
  const config::Scenario sc = opt.run.load();
  const bool fs = policy_registry().create(sc.scheduler.policy)->invoked();
  StatusReporter status(participant, id, msg::ComponentKind::logger);

  // Liveliness and deadline events arrive on middleware threads.
  std::mutex events_mutex;
  std::vector<std::string> events;
  const std::int64_t t0 = wall_ns();
  const auto event = [&](const std::string& component, const std::string& what, double vt) {
    char head[64];
    std::snprintf(head, sizeof head, "%.6f,%.6f,", static_cast<double>(wall_ns() - t0) * 1e-9, vt);
    const std::lock_guard lock(events_mutex);
    events.push_back(head + csv_text(component) + "," + csv_text(what));
  };
  auto grid = participant.create_reader<msg::PlantTrace>(transport::topics::plant_trace);
  auto invocations =
      participant.create_reader<msg::InvocationRecord>(transport::topics::invocation_record);
  auto windows = participant.create_reader<msg::JobStatistics>(transport::topics::job_statistics);
  auto jobs = participant.create_reader<msg::JobEventBatch>(transport::topics::job_events);
  auto time = participant.create_reader<msg::TimeControl>(transport::topics::time_control);
  auto statuses =
      participant.create_reader<msg::ComponentStatus>(transport::topics::component_status);
  auto heartbeats = participant.create_reader<msg::Heartbeat>(
      transport::topics::heartbeat, {.on_event = [&](const transport::StatusEvent& e) {
        if (e.kind == transport::EventKind::liveliness_changed)
          event("heartbeat",
                "liveliness changed: " + std::to_string(e.alive_count) + " alive, " +
                    std::to_string(e.not_alive_count) + " not alive",
                -1.0);
        else if (e.kind == transport::EventKind::deadline_missed)
          event("heartbeat", "a component missed its heartbeat deadline", -1.0);
      }});
  status.set(msg::ComponentState::starting, 0.0, "writing to " + opt.out.string());
  bool listening = false;

  const kernel::Time end = kernel::from_seconds(sc.duration);
  const kernel::Time grid_period = kernel::from_seconds(sc.sample_period);
  const auto grid_n = static_cast<std::size_t>((end + grid_period - 1) / grid_period);
  const kernel::Time win = kernel::from_seconds(sc.window);
  const auto windows_n = static_cast<std::size_t>((end + win - 1) / win);

  std::vector<std::vector<double>> outputs(sc.loops.size(), std::vector<double>(grid_n));
  std::vector<std::size_t> grid_got(sc.loops.size(), 0);
  std::map<std::uint64_t, sim::Invocation> inv;
  std::map<std::uint64_t, msg::JobStatistics> win_msgs;
  std::map<std::uint64_t, std::vector<msg::JobEvent>> batches;
  std::size_t job_events = 0;
  std::optional<msg::TimeControl> run_end;
  bool started = false;

  std::vector<transport::Sample<msg::PlantTrace>> gbuf;
  std::vector<transport::Sample<msg::InvocationRecord>> ibuf;
  std::vector<transport::Sample<msg::JobStatistics>> wbuf;
  std::vector<transport::Sample<msg::JobEventBatch>> jbuf;
  std::vector<transport::Sample<msg::TimeControl>> tbuf;
  std::vector<transport::Sample<msg::ComponentStatus>> sbuf;
  std::vector<transport::Sample<msg::Heartbeat>> hbuf;
  // Heartbeats come every 200 ms; a second of silence names the lost component.
  constexpr std::int64_t kSilence = 1'000'000'000;
  struct Seen {
    std::int64_t last = 0;
    double virtual_time = 0.0;
    bool lost = false;
  };
  std::map<std::string, Seen> seen;
  const auto complete = [&] {
    if (!run_end) return false;
    for (std::size_t n : grid_got)
      if (n < grid_n) return false;
    return inv.size() >= run_end->invocations && job_events >= run_end->job_events &&
           win_msgs.size() > windows_n;
  };
  std::int64_t end_seen = 0;
  const auto missing = [&] {
    std::string m;
    for (std::size_t l = 0; l < sc.loops.size(); ++l)
      m += " grid[" + std::to_string(l) + "] " + std::to_string(grid_got[l]) + "/" +
           std::to_string(grid_n);
    std::uint64_t first_missing = 0;
    while (inv.count(first_missing)) ++first_missing;
    return m + ", invocations " + std::to_string(inv.size()) + "/" +
           std::to_string(run_end ? run_end->invocations : 0) + " (first missing " +
           std::to_string(first_missing) + "), job events " + std::to_string(job_events) + "/" +
           std::to_string(run_end ? run_end->job_events : 0) + ", windows " +
           std::to_string(win_msgs.size()) + "/" + std::to_string(windows_n + 1);
  };
  while (!stop_requested()) {
    // Ready means: every trace reader has matched its writer (docs/deploy.md).
    if (!listening && grid.matched_count() > 0 && invocations.matched_count() > 0 &&
        windows.matched_count() > 0 && jobs.matched_count() > 0 && time.matched_count() > 0) {
      listening = true;
      status.set(msg::ComponentState::ready, 0.0, "listening");
    }
    (void)grid.wait_for_data(std::chrono::milliseconds(20));
    gbuf.clear();
    grid.take(gbuf);
    for (const auto& s : gbuf) {
      if (!s.info.valid_data || s.data.executor_id != opt.executor_id ||
          s.data.loop_id >= sc.loops.size())
        continue;
      for (std::size_t i = 0; i < s.data.outputs.size(); ++i)
        if (s.data.first + i < grid_n) {
          outputs[s.data.loop_id][s.data.first + i] = s.data.outputs[i];
          ++grid_got[s.data.loop_id];
        }
    }
    ibuf.clear();
    invocations.take(ibuf);
    for (const auto& s : ibuf) {
      if (!s.info.valid_data || s.data.executor_id != opt.executor_id) continue;
      sim::Invocation v;
      v.seq = s.data.seq;
      v.t = s.data.t_ns;
      v.measured_utilisation = s.data.measured_utilisation;
      v.actual_utilisation = s.data.actual_utilisation;
      v.periods = s.data.periods;
      v.outcome = static_cast<sim::Invocation::Outcome>(s.data.outcome);
      v.applied_at = s.data.applied_ns;
      if (v.outcome != sim::Invocation::Outcome::Applied)
        event("executor", "fallback at invocation " + std::to_string(v.seq) + " (no valid command)",
              kernel::to_seconds(v.t));
      inv[v.seq] = std::move(v);
    }
    wbuf.clear();
    windows.take(wbuf);
    for (auto& s : wbuf)
      if (s.info.valid_data && s.data.executor_id == opt.executor_id)
        win_msgs[s.data.seq] = std::move(s.data);
    jbuf.clear();
    jobs.take(jbuf);
    for (auto& s : jbuf)
      if (s.info.valid_data && s.data.executor_id == opt.executor_id &&
          !batches.count(s.data.seq)) {
        job_events += s.data.events.size();
        batches[s.data.seq] = std::move(s.data.events);
      }
    tbuf.clear();
    time.take(tbuf);
    for (const auto& s : tbuf) {
      if (!s.info.valid_data || s.data.executor_id != opt.executor_id) continue;
      if (s.data.kind == msg::TimeControlKind::run_start) {
        started = true;
        status.set(msg::ComponentState::running, 0.0);
      } else if (s.data.kind == msg::TimeControlKind::run_end) {
        run_end = s.data;
        end_seen = wall_ns();
      } else if (s.data.kind == msg::TimeControlKind::run_abort) {
        status.set(msg::ComponentState::failed, s.data.virtual_time,
                   "run aborted: " + s.data.message);
        throw std::runtime_error("the executor aborted the run: " + s.data.message);
      }
    }
    sbuf.clear();
    statuses.take(sbuf);
    for (const auto& s : sbuf)
      if (s.info.valid_data && s.data.component_id != id)
        event(s.data.component_id,
              std::string(to_string(s.data.state)) + (s.data.message.empty() ? "" : ": ") +
                  s.data.message,
              s.data.virtual_time);
    hbuf.clear();
    heartbeats.take(hbuf);
    const std::int64_t now = wall_ns();
    for (const auto& s : hbuf) {
      if (!s.info.valid_data || s.data.component_id == id) continue;
      auto& c = seen[s.data.component_id];
      if (c.lost) event(s.data.component_id, "heartbeat is back", s.data.virtual_time);
      c = {now, s.data.virtual_time, false};
    }
    for (auto& [name, c] : seen)
      if (!c.lost && now - c.last > kSilence) {
        c.lost = true;
        event(name, "lost: no heartbeat for 1 s", c.virtual_time);
      }
    if (!inv.empty()) status.progress(kernel::to_seconds(inv.rbegin()->second.t));
    if (complete()) break;
    if (run_end && static_cast<double>(wall_ns() - end_seen) * 1e-9 > opt.drain_timeout)
      throw std::runtime_error("the run ended but its traces are incomplete after " +
                               std::to_string(opt.drain_timeout) + " s:" + missing());
    if (!started && !run_end && static_cast<double>(wall_ns() - t0) * 1e-9 > opt.start_timeout)
      throw std::runtime_error("no run started within " + std::to_string(opt.start_timeout) + " s");
  }
  if (!complete()) {
    status.set(msg::ComponentState::stopped, 0.0, "stopped before the run ended");
    return 130;
  }

  // Rebuild the executor's record exactly as the executor had it.
  sim::ExecutorRecord rec;
  for (auto& [k, v] : inv) rec.invocations.push_back(std::move(v));
  for (const auto& [k, m] : win_msgs) {
    if (k >= windows_n) {  // the totals, after the run
      for (const auto& t : m.tasks) rec.totals.push_back({t.released, t.completed, t.missed});
      continue;
    }
    sim::Window w;
    w.t0 = static_cast<kernel::Time>(k) * win;
    w.t1 = std::min(end, w.t0 + win);
    w.busy_fraction = m.busy_fraction;
    for (const auto& t : m.tasks) w.missed.push_back(t.missed);
    rec.windows.push_back(std::move(w));
  }
  for (const auto& [k, b] : batches)
    for (const auto& e : b)
      rec.jobs.push_back({e.t_ns, e.task, e.job, static_cast<kernel::EventKind>(e.kind)});
  // Commands refused while waiting (stale, duplicate, invalid) are only in the executor's count.
  rec.rejected = run_end->rejected_commands;
  rec.foreign = run_end->foreign_commands;

  const auto result = sim::collect(sc, fs, rec, outputs, grid_period);
  report::write_outputs(result, opt.out);
  {
    std::ofstream ev(opt.out / "events.csv");
    ev << "wall_s,virtual_s,component,event\n";
    const std::lock_guard lock(events_mutex);
    for (const auto& e : events) ev << e << "\n";
  }
  status.set(msg::ComponentState::stopped, sc.duration, "wrote " + opt.out.string());
  return 0;
}

}  // namespace fbsched::component
