#include "fbsched/component/realtime.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>

#include "fbsched/component/dds_ports.hpp"
#include "fbsched/component/policies.hpp"
#include "fbsched/component/trace_publisher.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sim/executor.hpp"
#include "fbsched/sim/plant_sim.hpp"
#include "fbsched/sim/simulate.hpp"

namespace fbsched::component {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

namespace {

// The newest command for one executor, filled from a middleware thread.
struct Mailbox {
  std::optional<msg::PeriodCommand> command;
  std::uint64_t newest_seq = 0;                    // wire seq of the newest command received
  std::map<std::uint64_t, std::int64_t> arrivals;  // recent commands' arrival times, by seq
};

// Commands for every executor of this process, taken by a thread of its own
// as they arrive, so their arrival time (hence the decision latency) is exact.
class CommandDesk {
 public:
  explicit CommandDesk(transport::Participant& p)
      : reader_(p.create_reader<msg::PeriodCommand>(transport::topics::period_command)),
        thread_([this] {
          while (!done_)
            if (reader_.wait_for_data(std::chrono::milliseconds(10))) drain();
        }) {}
  ~CommandDesk() {
    done_ = true;
    thread_.join();
  }
  CommandDesk(const CommandDesk&) = delete;
  CommandDesk& operator=(const CommandDesk&) = delete;
  void add(std::uint32_t id) {
    const std::lock_guard lock(mutex_);
    boxes_[id];
  }
  /// The newest command for `id` newer than `after` (wire seq), if any.
  std::optional<msg::PeriodCommand> newest(std::uint32_t id, std::uint64_t after) {
    const std::lock_guard lock(mutex_);
    auto& b = boxes_[id];
    if (b.command && b.command->seq > after) return b.command;
    return std::nullopt;
  }
  /// When the command answering report `seq` arrived, if it did.
  std::optional<std::int64_t> arrival(std::uint32_t id, std::uint64_t seq) {
    const std::lock_guard lock(mutex_);
    const auto& a = boxes_[id].arrivals;
    const auto it = a.find(seq);
    return it == a.end() ? std::nullopt : std::optional(it->second);
  }
  /// Decision latencies [s] since the last call: command arrival - report sent.
  std::vector<double> latencies() {
    const std::lock_guard lock(mutex_);
    std::vector<double> out;
    out.swap(latencies_);
    return out;
  }
  [[nodiscard]] std::uint64_t foreign() const noexcept { return foreign_; }
  [[nodiscard]] bool connected() const { return reader_.matched_count() > 0; }

 private:
  // On the desk's own thread, which only takes and stamps: taking from a
  // middleware listener would deadlock against a take on another thread.
  void drain() {
    std::vector<transport::Sample<msg::PeriodCommand>> got;
    reader_.take(got);
    if (got.empty()) return;
    const std::int64_t now = wall_ns();
    const std::lock_guard lock(mutex_);
    for (auto& s : got) {
      if (!s.info.valid_data || s.data.seq == 0) continue;
      const auto it = boxes_.find(s.data.executor_id);
      if (it == boxes_.end()) {
        ++foreign_;
        continue;
      }
      // A command answering a report sent before this process started is
      // a transient-local replay from an earlier run with the same id.
      if (s.data.report_wall_ns < started_) continue;
      if (s.data.seq <= it->second.newest_seq) continue;  // older than what we have
      it->second.newest_seq = s.data.seq;
      it->second.arrivals[s.data.seq] = now;
      if (it->second.arrivals.size() > 256) it->second.arrivals.erase(it->second.arrivals.begin());
      if (s.data.report_wall_ns > 0)
        latencies_.push_back(static_cast<double>(now - s.data.report_wall_ns) * 1e-9);
      it->second.command = std::move(s.data);
    }
  }
  // Declared before the reader: its listener may use them as soon as it exists.
  std::mutex mutex_;
  std::map<std::uint32_t, Mailbox> boxes_;
  std::vector<double> latencies_;
  std::uint64_t foreign_ = 0;
  std::atomic<bool> done_{false};
  const std::int64_t started_ = wall_ns();
  transport::Reader<msg::PeriodCommand> reader_;
  std::thread thread_;
};

// One executor's scheduler port: publishes the report and answers with the
// newest command already received (for an earlier report). Never waits.
class RealtimeSchedulerPort final : public sim::SchedulerPort {
 public:
  /// `period_ns`: T_FS in wall time, the time each answer has.
  RealtimeSchedulerPort(std::uint32_t id, transport::Writer<msg::UtilisationReport>& reports,
                        transport::Writer<msg::TrueExecutionTimes>* truth, CommandDesk& desk,
                        std::int64_t period_ns)
      : id_(id), reports_(reports), truth_(truth), desk_(desk), period_ns_(period_ns) {}

  std::optional<sim::Command> decide(const sim::Report& r) override {
    judge(wall_ns());
    auto c = desk_.newest(id_, applied_);
    if (truth_ != nullptr) (void)truth_->write(truth_message(id_, r));
    const auto rep = report_message(id_, r);
    if (auto st = reports_.write(rep); !st) ++write_errors_;
    ++reports_sent_;
    sent_.emplace_back(rep.seq, rep.wall_ns);
    if (!c) return std::nullopt;
    applied_ = c->seq;
    return sim::Command{c->seq - 1, c->periods};
  }
  /// A decision is missed when its command has not arrived one T_FS after
  /// its report was sent, i.e. when the next report is due (not when it is
  /// actually sent: an executor that stalls and catches up sends two at once).
  void judge(std::int64_t now) {
    while (!sent_.empty() && now - sent_.front().second >= period_ns_) {
      const auto [seq, at] = sent_.front();
      const auto arrived = desk_.arrival(id_, seq);
      if (!arrived || *arrived - at > period_ns_) ++missed_;
      sent_.pop_front();
    }
  }
  [[nodiscard]] std::uint64_t missed() const noexcept { return missed_; }
  [[nodiscard]] std::uint64_t reports() const noexcept { return reports_sent_; }
  [[nodiscard]] std::uint64_t write_errors() const noexcept { return write_errors_; }

 private:
  std::uint32_t id_;
  transport::Writer<msg::UtilisationReport>& reports_;
  transport::Writer<msg::TrueExecutionTimes>* truth_;
  CommandDesk& desk_;
  std::int64_t period_ns_;
  std::deque<std::pair<std::uint64_t, std::int64_t>> sent_;  // reports not yet judged: seq, sent at
  std::uint64_t applied_ = 0, missed_ = 0, reports_sent_ = 0, write_errors_ = 0;
};

// The plant over DDS in real time. A sample is the newest state received,
// predicted forward to the sampling instant with the loop's model and the
// input last sent: the newest output alone is 1-3 ms old, which in loops of
// 1.4-7 ms periods cost accuracy and, under load, stability.
class RealtimePlantPort final : public sim::PlantPort {
 public:
  RealtimePlantPort(transport::Participant& p, std::uint32_t id,
                    const std::vector<config::LoopSpec>& loops, const std::string& qos)
      : id_(id),
        outputs_(p.create_reader<msg::PlantOutput>(transport::topics::plant_output,
                                                   p.qos().profile(qos))),
        actuations_(p.create_writer<msg::ActuatorCommand>(transport::topics::actuator_command)),
        newest_(loops.size()),
        u_(loops.size(), 0.0),
        seq_(loops.size(), 0) {
    for (const auto& l : loops) model_.emplace_back(l.plant);
  }
  double sample(std::size_t loop, sim::Time t) override {
    buf_.clear();
    outputs_.take(buf_);
    for (auto& s : buf_)
      if (s.info.valid_data && s.data.executor_id == id_ && s.data.loop_id < newest_.size() &&
          !s.data.output.empty() &&
          (!newest_[s.data.loop_id] ||
           s.data.virtual_time >= newest_[s.data.loop_id]->virtual_time))
        newest_[s.data.loop_id] = std::move(s.data);
    const auto& o = newest_.at(loop);
    if (!o) return 0.0;
    auto& m = model_[loop];
    if (static_cast<Eigen::Index>(o->state.size()) != m.model().states()) return o->output[0];
    m.set_state(Eigen::Map<const Eigen::VectorXd>(o->state.data(),
                                                  static_cast<Eigen::Index>(o->state.size())));
    m.set_input(u_[loop]);
    m.advance(kernel::to_seconds(t) - o->virtual_time);  // no-op if the plant is ahead
    return m.output0();
  }
  void actuate(std::size_t loop, sim::Time t, double u) override {
    u_.at(loop) = u;
    msg::ActuatorCommand a;
    a.executor_id = id_;
    a.loop_id = static_cast<std::uint32_t>(loop);
    a.seq = ++seq_.at(loop);
    a.virtual_time = kernel::to_seconds(t);
    a.u = {u};
    a.wall_ns = wall_ns();
    (void)actuations_.write(a);
  }
  void finish(sim::Time) override {}
  [[nodiscard]] bool connected() const {
    return outputs_.matched_count() > 0 && actuations_.matched_count() > 0;
  }

 private:
  std::uint32_t id_;
  transport::Reader<msg::PlantOutput> outputs_;
  transport::Writer<msg::ActuatorCommand> actuations_;
  std::vector<std::optional<msg::PlantOutput>> newest_;
  std::vector<core::LtiPlant> model_;
  std::vector<double> u_;
  std::vector<std::uint64_t> seq_;
  std::vector<transport::Sample<msg::PlantOutput>> buf_;
};

struct Instance {
  std::uint32_t id = 0;
  double offset = 0.0;  // wall seconds after the fleet's start at which its virtual time starts
  config::Scenario sc;
  bool fs = true;
  std::unique_ptr<sim::PlantSim> local_plant;
  std::unique_ptr<RealtimePlantPort> dds_plant;
  std::unique_ptr<RealtimeSchedulerPort> port;
  std::unique_ptr<sim::Executor> ex;
};

}  // namespace

int run_realtime_executor(const RealtimeOptions& opt, transport::Participant& participant,
                          const std::string& id) {
  if (opt.executors == 0) throw UsageError("--executors must be at least 1");
  if (opt.plant != "local" && opt.plant != "dds")
    throw UsageError("--plant must be 'local' or 'dds'");
  if (opt.plant == "dds" && opt.executors != 1)
    throw UsageError("--plant dds supports one executor per process");
  const auto registry = policy_registry();
  StatusReporter status(participant, id, msg::ComponentKind::executor);
  status.set(msg::ComponentState::starting, 0.0, std::to_string(opt.executors) + " executors");

  // Refuse ids that a live executor already uses: it reports every T_FS, so
  // two different reports for one id within the window mean a live one.
  auto reports =
      participant.create_writer<msg::UtilisationReport>(transport::topics::utilisation_report);
  {
    auto probe =
        participant.create_reader<msg::UtilisationReport>(transport::topics::utilisation_report);
    std::map<std::uint32_t, std::set<std::uint64_t>> seen;
    std::vector<transport::Sample<msg::UtilisationReport>> buf;
    const auto until = wall_ns() + static_cast<std::int64_t>(opt.collision_window * 1e9);
    while (wall_ns() < until && !stop_requested()) {
      (void)probe.wait_for_data(std::chrono::milliseconds(20));
      buf.clear();
      probe.take(buf);
      for (const auto& s : buf)
        if (s.info.valid_data && s.data.executor_id >= opt.first_id &&
            s.data.executor_id - opt.first_id < opt.executors)
          seen[s.data.executor_id].insert(s.data.seq);
    }
    std::string taken;
    for (const auto& [e, seqs] : seen)
      if (seqs.size() >= 2) taken += (taken.empty() ? "" : ", ") + std::to_string(e);
    if (!taken.empty()) {
      status.set(msg::ComponentState::failed, 0.0, "executor id collision: " + taken);
      throw std::runtime_error(
          "executor id " + taken + " is already used by a live executor on domain " +
          std::to_string(participant.domain_id()) + " (choose other ids with --executor-id)");
    }
  }

  CommandDesk desk(participant);
  std::optional<transport::Writer<msg::TrueExecutionTimes>> truth;
  std::vector<Instance> fleet(opt.executors);
  for (std::uint32_t k = 0; k < opt.executors; ++k) {
    Instance& in = fleet[k];
    in.id = opt.first_id + k;
    RunOptions run = opt.run;
    if (!opt.scenarios.empty()) run.scenario = opt.scenarios[k % opt.scenarios.size()];
    in.sc = run.load();
    if (opt.executors > 1) in.sc.seed += k;
    const auto policy = registry.create(in.sc.scheduler.policy);
    in.fs = policy->invoked();
    if (policy->needs_truth() && !truth)
      truth.emplace(participant.create_writer<msg::TrueExecutionTimes>(
          transport::topics::true_execution_times));
    desk.add(in.id);
    in.port = std::make_unique<RealtimeSchedulerPort>(
        in.id, reports, policy->needs_truth() ? &*truth : nullptr, desk,
        static_cast<std::int64_t>(in.sc.scheduler.period / opt.speed * 1e9));
    sim::PlantPort* plant = nullptr;
    if (opt.plant == "local") {
      in.local_plant = std::make_unique<sim::PlantSim>(in.sc);
      plant = in.local_plant.get();
    } else {
      in.dds_plant =
          std::make_unique<RealtimePlantPort>(participant, in.id, in.sc.loops, opt.plant_qos);
      plant = in.dds_plant.get();
    }
    sim::ExecutorSettings settings;
    settings.fs_task = in.fs;
    settings.log_jobs = !opt.out.empty() && opt.executors <= 16;
    settings.realtime = true;
    in.ex = std::make_unique<sim::Executor>(in.sc, *plant, in.port.get(), settings);
    // Golden-ratio spread: any number of ids covers the period evenly.
    if (opt.stagger && opt.plant == "local")
      in.offset = in.sc.scheduler.period / opt.speed *
                  std::fmod(static_cast<double>(in.id - 1) * 0.6180339887, 1.0);
  }

  const auto secs = std::chrono::duration<double>(opt.peer_timeout);
  if (opt.peer_timeout > 0 && fleet.front().fs &&
      !wait_until([&] { return reports.matched_count() > 0 && desk.connected(); }, secs))
    throw std::runtime_error("no scheduler appeared within " + std::to_string(opt.peer_timeout) +
                             " s");
  // With a DDS plant the run is recorded by a logger, as in lockstep.
  std::optional<transport::Writer<msg::TimeControl>> time;
  std::unique_ptr<TracePublisher> traces;
  std::optional<transport::Reader<msg::ComponentStatus>> peers;
  if (opt.plant == "dds") {
    time.emplace(participant.create_writer<msg::TimeControl>(transport::topics::time_control));
    traces = std::make_unique<TracePublisher>(participant, fleet.front().id);
    traces->attach(*fleet.front().ex, fleet.front().sc);
    peers.emplace(
        participant.create_reader<msg::ComponentStatus>(transport::topics::component_status));
    if (!wait_until(
            [&] { return fleet.front().dds_plant->connected() && time->matched_count() > 0; },
            secs))
      throw std::runtime_error("no real-time plant appeared within " +
                               std::to_string(opt.peer_timeout) + " s");
    bool ready = false;
    if (!wait_until(
            [&] {
              ready = logger_in_state(*peers, {msg::ComponentState::ready}) || ready;
              return ready && traces->connected();
            },
            secs))
      throw std::runtime_error("no logger appeared within " + std::to_string(opt.peer_timeout) +
                               " s");
  }
  if (stop_requested()) return 130;

  const std::int64_t start = wall_ns();
  if (time) {
    msg::TimeControl tc;
    tc.executor_id = fleet.front().id;
    tc.kind = msg::TimeControlKind::run_start;
    tc.horizon = fleet.front().sc.duration;
    tc.wall_ns = start;  // the plant paces its own clock from the same instant
    tc.message = "speed=" + std::to_string(opt.speed);
    (void)time->write(tc);
  }
  status.set(msg::ComponentState::running, 0.0, std::to_string(opt.executors) + " executors");

  double horizon = 0.0, last_offset = 0.0;
  for (const auto& in : fleet) {
    horizon = std::max(horizon, in.sc.duration);
    last_offset = std::max(last_offset, in.offset);
  }
  std::vector<double> all_latencies, window_latencies;
  std::int64_t last_print = start;
  std::uint64_t decisions_before = 0;
  for (std::int64_t step = 1;; ++step) {
    const double wall_s = static_cast<double>(step) * opt.step;
    const double virtual_s = std::min(horizon, wall_s * opt.speed);
    const std::int64_t due = start + static_cast<std::int64_t>(wall_s * 1e9);
    while (wall_ns() < due && !stop_requested())
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    if (stop_requested()) break;
    for (auto& in : fleet) {
      const double v = std::clamp((wall_s - in.offset) * opt.speed, 0.0, in.sc.duration);
      if (v > 0.0) in.ex->run_until(kernel::from_seconds(v));
    }
    auto lat = desk.latencies();
    window_latencies.insert(window_latencies.end(), lat.begin(), lat.end());
    const std::int64_t now = wall_ns();
    if (now - last_print >= 1'000'000'000 || virtual_s >= horizon) {
      std::uint64_t decisions = 0, missed = 0;
      for (const auto& in : fleet) {
        decisions += in.port->reports();
        missed += in.port->missed();
      }
      char text[200];
      std::snprintf(text, sizeof text,
                    "%u executors, %.0f decisions/s, latency p50 %.0f us p99 %.0f us max %.0f us, "
                    "missed %llu",
                    opt.executors,
                    static_cast<double>(decisions - decisions_before) /
                        (static_cast<double>(now - last_print) * 1e-9),
                    percentile(window_latencies, 50) * 1e6, percentile(window_latencies, 99) * 1e6,
                    percentile(window_latencies, 100) * 1e6,
                    static_cast<unsigned long long>(missed));
      status.progress(virtual_s, text);
      all_latencies.insert(all_latencies.end(), window_latencies.begin(), window_latencies.end());
      window_latencies.clear();
      decisions_before = decisions;
      last_print = now;
    }
    if ((wall_s - last_offset) * opt.speed >= horizon) break;
  }
  for (auto& in : fleet) in.ex->finish();
  // The last reports get their full period too before they are judged.
  if (!stop_requested()) {
    double period = 0.0;
    for (const auto& in : fleet) period = std::max(period, in.sc.scheduler.period / opt.speed);
    std::this_thread::sleep_for(std::chrono::duration<double>(period));
    const std::int64_t now = wall_ns();
    for (auto& in : fleet) in.port->judge(now);
  }
  if (time) {
    msg::TimeControl tc;
    tc.executor_id = fleet.front().id;
    tc.kind = stop_requested() ? msg::TimeControlKind::run_abort : msg::TimeControlKind::run_end;
    tc.virtual_time = horizon;
    if (!stop_requested()) traces->finish(*fleet.front().ex, fleet.front().sc, tc);
    tc.wall_ns = wall_ns();
    (void)time->write(tc);
    if (!stop_requested() && !wait_for_logger_done(*peers, std::chrono::seconds(15)))
      std::fprintf(stderr,
                   "fbsched-executor: warning: the logger did not confirm the end of the run\n");
  }

  std::uint64_t missed = 0, reports_sent = 0, write_errors = 0;
  for (const auto& in : fleet) {
    missed += in.port->missed();
    reports_sent += in.port->reports();
    write_errors += in.port->write_errors();
  }
  if (!opt.out.empty()) {
    std::filesystem::create_directories(opt.out);
    std::ofstream csv(opt.out / "fleet.csv");
    csv << "executor_id,scenario,seed,mean_error,reports,missed_decisions,applied,held,fallback,"
           "deadline_misses\n";
    for (const auto& in : fleet) {
      std::uint64_t applied = 0, held = 0, fallback = 0, dmiss = 0;
      for (const auto& inv : in.ex->record().invocations) {
        if (inv.outcome == sim::Invocation::Outcome::Applied)
          ++applied;
        else if (inv.outcome == sim::Invocation::Outcome::Held)
          ++held;
        else
          ++fallback;
      }
      for (const auto& t : in.ex->record().totals) dmiss += t.deadline_misses;
      double mean_error = std::numeric_limits<double>::quiet_NaN();
      if (in.local_plant) {
        std::vector<std::vector<double>> grid;
        for (std::size_t l = 0; l < in.local_plant->loops(); ++l)
          grid.push_back(in.local_plant->recorded(l));
        const auto result =
            sim::collect(in.sc, in.fs, in.ex->record(), grid, in.local_plant->grid_period());
        report::write_outputs(result, opt.out / ("executor-" + std::to_string(in.id)));
        mean_error = result.summary.mean_error;
      }
      char row[256];
      std::snprintf(row, sizeof row, "%u,%s,%llu,%.10g,%llu,%llu,%llu,%llu,%llu,%llu\n", in.id,
                    in.sc.name.c_str(), static_cast<unsigned long long>(in.sc.seed), mean_error,
                    static_cast<unsigned long long>(in.port->reports()),
                    static_cast<unsigned long long>(in.port->missed()),
                    static_cast<unsigned long long>(applied), static_cast<unsigned long long>(held),
                    static_cast<unsigned long long>(fallback),
                    static_cast<unsigned long long>(dmiss));
      csv << row;
    }
    std::ofstream lat(opt.out / "latency.csv");
    lat << "latency_s\n";
    for (double l : all_latencies) lat << l << "\n";
  }
  char text[300];
  std::snprintf(text, sizeof text,
                "done: %u executors, %llu reports, %llu missed decisions, latency p50 %.0f us p99 "
                "%.0f us max %.0f us, "
                "%llu report write errors, %llu commands for other executors",
                opt.executors, static_cast<unsigned long long>(reports_sent),
                static_cast<unsigned long long>(missed), percentile(all_latencies, 50) * 1e6,
                percentile(all_latencies, 99) * 1e6, percentile(all_latencies, 100) * 1e6,
                static_cast<unsigned long long>(write_errors),
                static_cast<unsigned long long>(desk.foreign()));
  status.set(msg::ComponentState::stopped, horizon, text);
  return stop_requested() ? 130 : 0;
}

}  // namespace fbsched::component
