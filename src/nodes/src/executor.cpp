// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>

#include "fbsched/node/realtime.hpp"
#include "fbsched/nodes/scheduler.hpp"
#include "fbsched/report/csv.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/sim/simulate.hpp"
#include "fbsched/wire/wire.hpp"

namespace fbsched::nodes {
namespace {
// How long a lockstep await polls before it sleeps [ns]: above a loopback
// round trip on either vendor (Cyclone about 30 us, Fast DDS about 100 us).
// FBSCHED_LOCKSTEP_SPIN_US replaces it (0: always sleep), for benchmarks.
std::int64_t lockstep_spin_ns() {
  const char* v = std::getenv("FBSCHED_LOCKSTEP_SPIN_US");
  if (v == nullptr || *v == '\0') return 200'000;
  char* end = nullptr;
  const long long us = std::strtoll(v, &end, 10);
  if (*end != '\0' || us < 0 || us > 1'000'000)
    throw node::NodeError(std::string("FBSCHED_LOCKSTEP_SPIN_US: expected 0..1000000 (us), got '") +
                          v + "'");
  return us * 1000;
}

// Decision latencies for a status line; none recorded is said, never printed as NaN.
std::string latency_text(const std::vector<double>& v) {
  if (v.empty()) return "no decision latency recorded";
  char t[96];
  std::snprintf(t, sizeof t, "latency p50 %.0f us p99 %.0f us max %.0f us", percentile(v, 50) * 1e6,
                percentile(v, 99) * 1e6, percentile(v, 100) * 1e6);
  return t;
}

}  // namespace

namespace {
// TimeControl.run_id: the launcher's run id (issue 10), else the scenario's name.
std::string run_id(const node::NodeContext& ctx, const config::Scenario& sc) {
  return ctx.run_id().empty() ? sc.name.substr(0, msg::kMaxName) : ctx.run_id();
}
}  // namespace

struct ExecutorNode::Instance {
  std::uint32_t id = 0;
  config::Scenario sc;
  bool fs = true, truth = false;
  double offset = 0.0;  // wall seconds after the fleet's start at which its virtual time starts
  std::unique_ptr<sim::PlantSim> local_plant;
  std::unique_ptr<LockstepPlantPort> lock_plant;
  std::unique_ptr<RealtimePlantPort> rt_plant;
  std::unique_ptr<LockstepSchedulerPort> lock_sched;
  std::unique_ptr<RealtimeSchedulerPort> rt_sched;
  std::unique_ptr<sim::Executor> ex;
  std::unique_ptr<TracePublisher> traces;
};

ExecutorNode::ExecutorNode(std::vector<config::Scenario> scenarios,
                           const sched::PolicyRegistry& registry, ExecutorOptions options)
    : scenarios_(std::move(scenarios)), registry_(registry), opt_(std::move(options)) {}

ExecutorNode::~ExecutorNode() = default;

const sim::ExecutorRecord& ExecutorNode::record(std::size_t k) const {
  return fleet_.at(k)->ex->record();
}

void ExecutorNode::configure(node::NodeContext& ctx) {
  ctx_ = &ctx;
  const bool rt = opt_.time == TimeModel::realtime;
  if (scenarios_.empty()) throw node::NodeError("executor: no scenario");
  if (opt_.executors == 0) throw node::NodeError("executor: --executors must be at least 1");
  if (opt_.plant != "local" && opt_.plant != "dds")
    throw node::NodeError("executor: --plant must be 'local' or 'dds', got '" + opt_.plant + "'");
  if (!rt && (opt_.executors != 1 || opt_.plant != "dds"))
    throw node::NodeError("executor: lockstep runs one executor with a DDS plant");
  if (rt && opt_.plant == "dds" && opt_.executors != 1)
    throw node::NodeError("executor: --plant dds supports one executor per process");
  if (rt && !(opt_.speed > 0.0)) throw node::NodeError("executor: real time needs a speed > 0");
  const bool dds_plant = opt_.plant == "dds";

  if (rt) {
    reports_.emplace(ctx.writer<msg::UtilisationReport>(transport::topics::utilisation_report));
    // Before anything else of ours is visible: a clashing executor must not
    // disturb the live ones it clashes with.
    if (opt_.collision_window > 0) check_collisions(ctx);
    desk_ = std::make_unique<CommandDesk>(ctx);
  }
  if (!rt || dds_plant)
    time_.emplace(ctx.writer<msg::TimeControl>(transport::topics::time_control));
  // Only a run with a logger needs the peers' status (and each reader is one
  // more endpoint for every participant on the domain to discover).
  if (!rt || dds_plant) peers_ = std::make_unique<node::NodeContext::PeerTable>(ctx);
  for (std::uint32_t k = 0; k < opt_.executors; ++k) {
    auto in = std::make_unique<Instance>();
    in->id = opt_.first_id + k;
    in->sc = scenarios_[k % scenarios_.size()];
    if (opt_.executors > 1) in->sc.seed += k;
    if (in->sc.tasks.size() > msg::kMaxTasks)
      throw node::NodeError("scenario has " + std::to_string(in->sc.tasks.size()) +
                            " tasks; the wire limit is " + std::to_string(msg::kMaxTasks));
    const auto policy = registry_.create(in->sc.scheduler.policy);  // validates the name
    in->fs = policy->invoked();
    in->truth = policy->needs_truth();
    sim::ExecutorSettings settings;
    settings.fs_task = in->fs;
    settings.realtime = rt;
    settings.fallback_after = opt_.fallback_after;
    settings.bound_schedulers = opt_.bound_schedulers;
    sim::PlantPort* plant = nullptr;
    sim::SchedulerPort* scheduler = nullptr;
    if (!rt) {
      settings.log_jobs = opt_.log_jobs;
      in->lock_plant = std::make_unique<LockstepPlantPort>(ctx, in->id, opt_.plant_timeout);
      plant = in->lock_plant.get();
      if (in->fs) {
        in->lock_sched = std::make_unique<LockstepSchedulerPort>(
            ctx, in->id, opt_.scheduler_timeout, in->truth, opt_.bound_schedulers);
        in->lock_sched->wait_through_loss(opt_.wait_through_loss);
        scheduler = in->lock_sched.get();
      }
    } else {
      settings.log_jobs = opt_.log_jobs && !opt_.out.empty() && opt_.executors <= 16;
      if (in->truth && !truth_)
        truth_.emplace(
            ctx.writer<msg::TrueExecutionTimes>(transport::topics::true_execution_times));
      desk_->add(in->id);
      in->rt_sched = std::make_unique<RealtimeSchedulerPort>(
          ctx.clock(), in->id, *reports_, in->truth ? &*truth_ : nullptr, *desk_,
          static_cast<std::int64_t>(in->sc.scheduler.period / opt_.speed * 1e9));
      scheduler = in->rt_sched.get();
      if (dds_plant) {
        in->rt_plant =
            std::make_unique<RealtimePlantPort>(ctx, in->id, in->sc.loops, opt_.plant_qos);
        in->rt_plant->set_staleness_bound(opt_.max_staleness);
        plant = in->rt_plant.get();
      } else {
        in->local_plant = std::make_unique<sim::PlantSim>(in->sc);
        plant = in->local_plant.get();
      }
      // Golden-ratio spread: any number of ids covers the period evenly.
      if (opt_.stagger && !dds_plant)
        in->offset = in->sc.scheduler.period / opt_.speed *
                     std::fmod(static_cast<double>(in->id - 1) * 0.6180339887, 1.0);
    }
    in->ex = std::make_unique<sim::Executor>(in->sc, *plant, scheduler, settings);
    if (!rt || (dds_plant && k == 0)) {
      in->traces = std::make_unique<TracePublisher>(ctx, in->id);
      in->traces->attach(*in->ex, in->sc, [this, &ctx](const sim::Invocation& inv) {
        // The run goes on with the fallback; the executor's verdict records it.
        if (opt_.time == TimeModel::lockstep && inv.outcome != sim::Invocation::Outcome::applied)
          ctx.status().set(msg::ComponentState::degraded, kernel::to_seconds(inv.t),
                           "scheduler: no valid command, fallback");
      });
    }
    horizon_ = std::max(horizon_, in->sc.duration);
    fleet_.push_back(std::move(in));
  }
  if (rt)
    pacer_ =
        std::make_unique<node::WallPacer>(opt_.speed, static_cast<std::int64_t>(opt_.step * 1e9));
  else if (opt_.speed > 0.0)
    pacer_ = std::make_unique<node::WallPacer>(
        opt_.speed, static_cast<std::int64_t>(fleet_.front()->sc.window / opt_.speed * 1e9));
  else
    pacer_ = std::make_unique<node::LockstepPacer>(kernel::from_seconds(fleet_.front()->sc.window));
  ctx.status().set(msg::ComponentState::starting, 0.0,
                   rt ? std::to_string(opt_.executors) + " executors"
                      : "executor " + std::to_string(opt_.first_id));
}

void ExecutorNode::publish_time(msg::TimeControl tc, const char* what, bool must) {
  if (!time_) return;
  tc.wall_ns = tc.wall_ns != 0 ? tc.wall_ns : ctx_->now();
  if (auto st = time_->write(tc); !st) {
    if (must) throw node::NodeError(std::string("publishing ") + what + ": " + st.message());
    std::fprintf(stderr, "%s: %s not published: %s\n", opt_.id.c_str(), what, st.message().c_str());
  }
}

// Outside readers are readers beyond the deployment's own, which have
// published a status by the time the peers before this one are there (the
// plant answered, the logger is ready): fbsched/time_control is read by the
// plants and loggers, and in lockstep every other writer of the executor must
// have matched the observers too (requests and actuations: plants; reports:
// schedulers; traces: loggers), or a monitor whose run-control reader was
// discovered first would miss the start of the other streams.
std::string ExecutorNode::logger_detail(const TracePublisher& traces) {
  return traces.describe() + "; time_control readers " + std::to_string(time_->matched_count()) +
         "; " + peers_->describe(msg::ComponentKind::logger, "logger");
}

bool ExecutorNode::prime_traces(node::NodeContext& ctx, TracePublisher& traces, double timeout_s) {
  traces.prime();
  // Bounded and never fatal: the logger has matched (await_peers), and a writer whose
  // acknowledgments never come (Cyclone DDS over iceoryx shared memory reports none for
  // its local readers) must not stop the run; a reader that then misses a first sample says so.
  const double wait = std::min(timeout_s, kPrimerWait);
  if (ctx.await([&] { return traces.primed(); }, wait)) return true;
  if (ctx.stop_requested()) return false;
  std::fprintf(stderr,
               "%s: warning: the trace primers were not acknowledged within %g s (%s); going on\n",
               opt_.id.c_str(), wait, logger_detail(traces).c_str());
  return true;
}

void ExecutorNode::add_observers_peer(std::vector<node::NodeContext::Peer>& peers) {
  if (opt_.observers == 0 || !time_) return;
  const auto n = opt_.observers;
  peers.push_back(
      {std::to_string(n) + (n == 1 ? " outside observer" : " outside observers") +
           " (readers of fbsched/time_control other than the deployment's plants and loggers, "
           "--wait-for-observers " +
           std::to_string(n) + ")",
       [this, n] {
         const auto count = [&](std::initializer_list<msg::ComponentKind> kinds) {
           return static_cast<std::int64_t>(peers_ ? peers_->count(kinds) : 0) + n;
         };
         using K = msg::ComponentKind;
         if (time_->matched_count() < count({K::plant, K::logger})) return false;
         if (opt_.time != TimeModel::lockstep) return true;
         const Instance& in = *fleet_.front();
         return (!in.lock_plant || in.lock_plant->fewest_readers() >= count({K::plant})) &&
                (!in.lock_sched || in.lock_sched->fewest_readers() >= count({K::scheduler})) &&
                (!in.traces || in.traces->fewest_readers() >= count({K::logger}));
       }});
}

void ExecutorNode::activate(node::NodeContext& ctx) {
  if (opt_.time == TimeModel::lockstep)
    start_lockstep(ctx);
  else
    start_realtime(ctx);
}

void ExecutorNode::start_lockstep(node::NodeContext& ctx) {
  Instance& in = *fleet_.front();
  // Every peer must be there before virtual time starts, or the run is not the scenario's.
  // The logger says `ready` once its own readers have matched every trace
  // writer, so no trace sample can go to a half-discovered reader.
  std::vector<node::NodeContext::Peer> peers{
      {"plant (topics fbsched/plant_sample_request, fbsched/plant_output)",
       [&] { return in.lock_plant->connected(); }}};
  if (in.lock_sched)
    peers.push_back({"scheduler (topics fbsched/utilisation_report, fbsched/period_command)",
                     [&] { return in.lock_sched->connected(); }});
  if (opt_.require_logger)
    peers.push_back(
        {"logger (topics fbsched/invocation_record, fbsched/job_statistics, fbsched/job_events)",
         [&] {
           return in.traces->connected() && time_->matched_count() > 0 &&
                  peers_->any(msg::ComponentKind::logger,
                              {msg::ComponentState::ready, msg::ComponentState::running});
         },
         [&] { return logger_detail(*in.traces); }});
  add_observers_peer(peers);
  if (!ctx.await_peers(peers, opt_.peer_timeout)) return;
  if (opt_.require_logger && !prime_traces(ctx, *in.traces, opt_.peer_timeout)) return;
  if (!in.lock_plant->handshake(opt_.peer_timeout) && !ctx.stop_requested())
    ctx.missing_peer("answer from the plant to the start-up handshake", opt_.peer_timeout);
  if (in.lock_sched && !in.lock_sched->handshake(opt_.peer_timeout) && !ctx.stop_requested())
    ctx.missing_peer("answer from the scheduler to the start-up handshake", opt_.peer_timeout);
  if (ctx.stop_requested()) return;
  msg::TimeControl tc;
  tc.executor_id = in.id;
  tc.kind = msg::TimeControlKind::run_start;
  tc.horizon = in.sc.duration;
  tc.run_id = run_id(ctx, in.sc);
  publish_time(tc, "run start", true);
  // The plant and the scheduler answer within tens of microseconds (inside
  // their listeners): poll for the answer that long before sleeping, which
  // saves a thread wake-up per exchange (docs/transport.md).
  ctx.set_spin_before_sleep(lockstep_spin_ns());
  start_wall_ = ctx.now();
  pacer_->start(start_wall_);
  ctx.status().set(msg::ComponentState::running, 0.0);
}

// Refuses ids that a live executor already uses: it reports every T_FS, so
// two different reports for one id within the window mean a live one.
void ExecutorNode::check_collisions(node::NodeContext& ctx) {
  auto probe = ctx.reader<msg::UtilisationReport>(transport::topics::utilisation_report);
  std::map<std::uint32_t, std::set<std::uint64_t>> seen;
  std::vector<transport::Sample<msg::UtilisationReport>> buf;
  // The predicate never holds: this listens for the whole window; `seen` is the result.
  (void)ctx.await(
      [&] {
        buf.clear();
        probe.take(buf);
        for (const auto& s : buf)
          if (s.info.valid_data && s.data.executor_id >= opt_.first_id &&
              s.data.executor_id - opt_.first_id < opt_.executors)
            seen[s.data.executor_id].insert(s.data.seq);
        return false;  // listen for the whole window
      },
      opt_.collision_window);
  std::string taken;
  for (const auto& [e, seqs] : seen)
    if (seqs.size() >= 2) taken += (taken.empty() ? "" : ", ") + std::to_string(e);
  if (!taken.empty()) {
    ctx.status().set(msg::ComponentState::failed, 0.0, "executor id collision: " + taken);
    throw node::NodeError(
        "executor id " + taken + " is already used by a live executor on domain " +
        std::to_string(ctx.participant().domain_id()) + " (choose other ids with --executor-id)");
  }
}

void ExecutorNode::start_realtime(node::NodeContext& ctx) {
  Instance& front = *fleet_.front();
  if (opt_.rt_priority > 0) {
    // This thread paces the run (the command desk's, made before, stays normal). Before the
    // start is announced: locking the memory takes a while.
    const auto prio = node::enter_realtime(opt_.rt_priority);
    priority_ = prio.text;
    if (!prio.ok())
      std::fprintf(stderr, "%s: --rt-priority: %s\n", opt_.id.c_str(), prio.text.c_str());
  }
  std::vector<node::NodeContext::Peer> peers;
  if (opt_.peer_timeout > 0 && front.fs)
    peers.push_back({"scheduler (topics fbsched/utilisation_report, fbsched/period_command)",
                     [&] { return reports_->matched_count() > 0 && desk_->connected(); }});
  if (front.rt_plant) {
    peers.push_back({"real-time plant (topics fbsched/plant_output, fbsched/actuator_command)",
                     [&] { return front.rt_plant->connected() && time_->matched_count() > 0; }});
    peers.push_back(
        {"logger (topics fbsched/invocation_record, fbsched/job_statistics, "
         "fbsched/job_events)",
         [&] {
           return front.traces->connected() &&
                  peers_->any(msg::ComponentKind::logger, {msg::ComponentState::ready});
         },
         [&] { return logger_detail(*front.traces); }});
  }
  add_observers_peer(peers);
  const double peer_timeout = opt_.peer_timeout > 0 ? opt_.peer_timeout : 15.0;
  if (!ctx.await_peers(peers, peer_timeout)) return;
  if (front.rt_plant && !prime_traces(ctx, *front.traces, peer_timeout)) return;
  // With a DDS plant the start is announced ahead: both clocks start at the
  // same wall instant, and no job samples a plant whose clock does not run.
  start_wall_ = ctx.now() + (front.rt_plant ? static_cast<std::int64_t>(opt_.start_lead * 1e9) : 0);
  msg::TimeControl tc;
  tc.executor_id = front.id;
  tc.kind = msg::TimeControlKind::run_start;
  tc.horizon = front.sc.duration;
  tc.run_id = run_id(ctx, front.sc);
  tc.wall_ns = start_wall_;  // the plant paces its own clock from the same instant
  tc.speed = opt_.speed;
  publish_time(tc, "run start", true);
  if (front.rt_plant && !ctx.await([&] { return front.rt_plant->running(); }, peer_timeout)) {
    if (ctx.stop_requested()) return;
    ctx.missing_peer("state sample from the real-time plant after the run start", peer_timeout);
  }
  std::string text = std::to_string(opt_.executors) + " executors";
  if (!priority_.empty()) text += "; " + priority_;
  // A plant whose clock started after the announced instant (it heard the start late: a stalled
  // or loaded process, a lost announcement repaired later) is waited for: the executor paces from
  // the plant's own start, which its first state sample shows, instead of catching up on jobs
  // whose plant did not run (that made runs under load start hundreds of ms behind and end
  // metres off).
  // Only beyond the lag bound: the sample's send time is a little after its virtual time was
  // taken (more if the plant was preempted in between), and a few ms are caught up harmlessly.
  if (const auto plant = front.rt_plant ? front.rt_plant->plant_start(opt_.speed) : std::nullopt;
      plant && static_cast<double>(*plant - start_wall_) * 1e-9 > opt_.max_lag) {
    char t[120];
    std::snprintf(t, sizeof t, "; the plant started %.1f ms after the announced start",
                  static_cast<double>(*plant - start_wall_) * 1e-6);
    text += t;
    start_wall_ = *plant;
  }
  pacer_->start(start_wall_);
  last_print_ = std::max(start_wall_, ctx.now());
  ctx.status().set(msg::ComponentState::running, 0.0, text);
}

node::StepResult ExecutorNode::step(node::NodeContext& ctx) {
  const auto target = pacer_->next(ctx.now());
  if (!target.due) return node::StepResult::idle(target.wake_at);
  if (opt_.time == TimeModel::lockstep) {
    Instance& in = *fleet_.front();
    in.ex->run_until(target.virtual_ns);
    if (in.lock_sched && in.lock_sched->alive_changed() && in.lock_sched->alive())
      ctx.status().set(msg::ComponentState::running, kernel::to_seconds(in.ex->now()),
                       "scheduler is back");
    if (in.ex->diverged()) {
      ctx.status().set(msg::ComponentState::degraded, kernel::to_seconds(in.ex->now()),
                       in.ex->record().verdict.reason);
      return node::StepResult::done();
    }
    ctx.status().progress(kernel::to_seconds(in.ex->now()));
    if (in.ex->now() >= in.ex->end()) return node::StepResult::done();
    return target.wake_at > 0 ? node::StepResult::idle(target.wake_at) : node::StepResult::busy();
  }
  const auto* wall = static_cast<const node::WallPacer*>(pacer_.get());
  const double wall_s = wall->elapsed_s();
  // How late this step runs behind its wall instant: jobs and actuations are that late too.
  const std::int64_t step_ns = static_cast<std::int64_t>(opt_.step * 1e9);
  const std::int64_t lag = ctx.now() - (target.wake_at - step_ns);
  worst_lag_ = std::max(worst_lag_, lag);
  ++steps_;
  if (lag >= step_ns) ++missed_steps_;  // it ran after the next step was due
  if (static_cast<double>(lag) * 1e-9 > opt_.max_lag && late_steps_++ == 0) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "real time not held: the executor ran %.1f ms behind the wall clock at t = "
                  "%.3f s (bound %.1f ms)",
                  static_cast<double>(lag) * 1e-6, wall_s * opt_.speed, opt_.max_lag * 1e3);
    degrade(wall_s * opt_.speed, why);
  }
  double last_offset = 0.0;
  for (auto& in : fleet_) {
    last_offset = std::max(last_offset, in->offset);
    const double lead = in->rt_plant ? opt_.actuation_lead : 0.0;
    const double v = std::clamp((wall_s - in->offset) * opt_.speed + lead, 0.0, in->sc.duration);
    if (v > 0.0) in->ex->run_until(kernel::from_seconds(v));
    if (in->rt_plant && in->rt_plant->staleness().over > 0 && in->ex->record().verdict.valid()) {
      const auto& st = in->rt_plant->staleness();
      char why[200];
      std::snprintf(why, sizeof why,
                    "real time not held: loop %zu sampled a state %.1f ms old at t = %.3f s "
                    "(bound %.1f ms)",
                    st.first_loop, std::isfinite(st.first_age) ? st.first_age * 1e3 : -1.0,
                    st.first_at, opt_.max_staleness * 1e3);
      degrade(st.first_at, std::isfinite(st.first_age)
                               ? why
                               : "real time not held: a job sampled loop " +
                                     std::to_string(st.first_loop) + " before any state arrived");
    }
    if (in->ex->diverged()) {
      ctx.status().set(msg::ComponentState::degraded, kernel::to_seconds(in->ex->now()),
                       in->ex->record().verdict.reason);
      if (fleet_.size() == 1) return node::StepResult::done();
    }
  }
  auto lat = desk_->latencies();
  window_latencies_.insert(window_latencies_.end(), lat.begin(), lat.end());
  const std::int64_t now = ctx.now();
  const double virtual_s = std::min(horizon_, wall_s * opt_.speed);
  if (now - last_print_ >= 1'000'000'000 || virtual_s >= horizon_) {
    std::uint64_t decisions = 0, missed = 0;
    for (const auto& in : fleet_) {
      decisions += in->rt_sched->reports();
      missed += in->rt_sched->missed();
    }
    char text[200];
    std::snprintf(text, sizeof text, "%u executors, %.0f decisions/s, %s, missed %llu",
                  opt_.executors,
                  static_cast<double>(decisions - decisions_before_) /
                      (static_cast<double>(now - last_print_) * 1e-9),
                  latency_text(window_latencies_).c_str(), static_cast<unsigned long long>(missed));
    ctx.status().progress(virtual_s, text);
    all_latencies_.insert(all_latencies_.end(), window_latencies_.begin(), window_latencies_.end());
    window_latencies_.clear();
    decisions_before_ = decisions;
    last_print_ = now;
  }
  if ((wall_s - last_offset) * opt_.speed >= horizon_) return node::StepResult::done();
  return node::StepResult::idle(target.wake_at);
}

void ExecutorNode::deactivate(node::NodeContext& ctx, bool aborted) {
  if (fleet_.empty()) return;
  if (opt_.time == TimeModel::lockstep)
    end_lockstep(ctx, aborted);
  else
    end_realtime(ctx, aborted);
}

void ExecutorNode::end_lockstep(node::NodeContext& ctx, bool aborted) {
  Instance& in = *fleet_.front();
  msg::TimeControl tc;
  tc.executor_id = in.id;
  tc.horizon = in.sc.duration;
  tc.run_id = run_id(ctx, in.sc);
  // A stop while the traces go out (SIGTERM): the run ends as aborted.
  const auto abort = [&] {
    tc.kind = msg::TimeControlKind::run_abort;
    tc.virtual_time = kernel::to_seconds(in.ex->now());
    tc.message = ctx.error().empty() ? "stopped by signal" : ctx.error().substr(0, msg::kMaxText);
    publish_time(tc, "run abort", false);
    if (ctx.error().empty())
      ctx.status().set(msg::ComponentState::stopped, tc.virtual_time, "stopped by signal");
  };
  if (aborted) {
    if (start_wall_ == 0) return;  // no run started: nothing to abort
    // The actuations still held count as received, as they would have on their own topic.
    try {
      in.lock_plant->flush();
    } catch (const node::NodeError& e) {
      std::fprintf(stderr, "%s: %s\n", opt_.id.c_str(), e.what());
    }
    abort();
    return;
  }
  in.ex->finish();
  run_wall_ = ctx.now();
  // The job log and the totals, then the end with the counts.
  in.traces->finish(*in.ex, in.sc, tc);
  if (ctx.stop_requested()) return abort();
  tc.kind = msg::TimeControlKind::run_end;
  tc.seq = 1;
  tc.virtual_time = kernel::to_seconds(in.ex->end());  // earlier than the duration if it diverged
  publish_time(tc, "run end", true);
  const double wall = static_cast<double>(ctx.now() - start_wall_) * 1e-9;
  char text[200];
  std::snprintf(
      text, sizeof text,
      "done: %.3f s virtual in %.3f s wall (%.3f s with the traces sent), %llu plant round trips "
      "(%llu actuations not carried by a request), %llu scheduler round trips",
      in.sc.duration, static_cast<double>(run_wall_ - start_wall_) * 1e-9, wall,
      static_cast<unsigned long long>(in.lock_plant->round_trips()),
      static_cast<unsigned long long>(in.lock_plant->actuations_sent()),
      static_cast<unsigned long long>(in.lock_sched ? in.lock_sched->round_trips() : 0));
  ctx.status().set(msg::ComponentState::stopping, in.sc.duration, text);
  // Leave only after the logger has its data (its status says stopped), so
  // no reliable sample is dropped with our writers.
  // A logger that does not confirm is warned about inside; the run's end does not change.
  if (opt_.require_logger) (void)ctx.await_logger_done(*peers_, opt_.peer_timeout);
  ctx.status().set(msg::ComponentState::stopped, in.sc.duration, text);
}

std::string ExecutorNode::fleet_text(const char* head) const {
  std::uint64_t missed = 0, reports = 0, write_errors = 0;
  for (const auto& in : fleet_) {
    missed += in->rt_sched->missed();
    reports += in->rt_sched->reports();
    write_errors +=
        in->rt_sched->write_errors() + (in->rt_plant ? in->rt_plant->write_errors() : 0);
  }
  char text[512];
  std::snprintf(
      text, sizeof text,
      "%s: %u executors, %llu reports, %llu missed decisions, %s, %llu report write errors, "
      "%llu commands for other executors, "
      "lag max %.1f ms (%llu steps over %.1f ms), %llu of %llu steps missed their "
      "pacing deadline",
      head, opt_.executors, static_cast<unsigned long long>(reports),
      static_cast<unsigned long long>(missed), latency_text(all_latencies_).c_str(),
      static_cast<unsigned long long>(write_errors),
      static_cast<unsigned long long>(desk_->foreign()), static_cast<double>(worst_lag_) * 1e-6,
      static_cast<unsigned long long>(late_steps_), opt_.max_lag * 1e3,
      static_cast<unsigned long long>(missed_steps_), static_cast<unsigned long long>(steps_));
  std::string out = text;
  if (!priority_.empty()) out += ", " + priority_;
  for (const auto& in : fleet_)
    if (in->rt_plant) {
      const auto& st = in->rt_plant->staleness();
      char more[160];
      if (std::isfinite(st.worst))
        std::snprintf(more, sizeof more, ", oldest sample %.1f ms (%llu over %.1f ms)",
                      st.worst * 1e3, static_cast<unsigned long long>(st.over),
                      opt_.max_staleness * 1e3);
      else
        std::snprintf(more, sizeof more, ", %llu samples without a state (or over %.1f ms)",
                      static_cast<unsigned long long>(st.over), opt_.max_staleness * 1e3);
      out += more;
    }
  return out;
}

void ExecutorNode::end_realtime(node::NodeContext& ctx, bool aborted) {
  for (auto& in : fleet_) in->ex->finish();
  const bool stopped = ctx.stop_requested() || aborted;
  // The last reports get their full period too before they are judged.
  if (!stopped && start_wall_ != 0) {
    double period = 0.0;
    for (const auto& in : fleet_) period = std::max(period, in->sc.scheduler.period / opt_.speed);
    (void)ctx.await([] { return false; }, period);  // a sleep that keeps the others stepping
    const std::int64_t now = ctx.now();
    for (auto& in : fleet_) in->rt_sched->judge(now);
  }
  if (time_ && start_wall_ != 0) {
    Instance& front = *fleet_.front();
    msg::TimeControl tc;
    tc.executor_id = front.id;
    tc.kind = stopped ? msg::TimeControlKind::run_abort : msg::TimeControlKind::run_end;
    tc.run_id = run_id(ctx, front.sc);
    tc.virtual_time = front.ex->diverged() ? kernel::to_seconds(front.ex->end()) : horizon_;
    if (!stopped) front.traces->finish(*front.ex, front.sc, tc);
    publish_time(tc, stopped ? "run abort" : "run end", false);
    // A logger that does not confirm is warned about inside; the outputs are written anyway.
    if (!stopped) (void)ctx.await_logger_done(*peers_, 15.0);
  }
  if (!opt_.out.empty() && start_wall_ != 0) write_fleet_outputs(ctx);
  if (ctx.error().empty())
    ctx.status().set(msg::ComponentState::stopped, horizon_, fleet_text("done"));
}

void ExecutorNode::write_fleet_outputs(node::NodeContext& ctx) {
  report::RunContext context;
  context.program = "fbsched-executor";
  context.execution = "distributed";
  context.vendor = ctx.participant().vendor();
  context.domain = ctx.participant().domain_id();
  context.speed = opt_.speed;
  context.started =
      std::chrono::system_clock::now() - std::chrono::nanoseconds(ctx.now() - start_wall_);
  report::create_output_dir(opt_.out);
  report::CsvWriter csv(opt_.out / "fleet.csv");
  for (const char* h : {"executor_id", "scenario", "seed", "mean_error", "reports",
                        "missed_decisions", "applied", "held", "fallback", "deadline_misses"})
    csv.text(h);
  csv.end();
  for (const auto& in : fleet_) {
    std::uint64_t applied = 0, held = 0, fallback = 0, dmiss = 0;
    for (const auto& inv : in->ex->record().invocations) {
      if (inv.outcome == sim::Invocation::Outcome::applied)
        ++applied;
      else if (inv.outcome == sim::Invocation::Outcome::held)
        ++held;
      else
        ++fallback;
    }
    for (const auto& t : in->ex->record().totals) dmiss += t.deadline_misses;
    std::optional<double> mean_error;  // missing without a local plant
    if (in->local_plant) {
      std::vector<std::vector<double>> grid;
      for (std::size_t l = 0; l < in->local_plant->loops(); ++l)
        grid.push_back(in->local_plant->recorded(l));
      const auto result =
          sim::collect(in->sc, in->fs, in->ex->record(), grid, in->local_plant->grid_period());
      report::write_outputs(result, opt_.out / ("executor-" + std::to_string(in->id)), context);
      mean_error = result.summary.mean_error;
    }
    csv.integer(std::uint64_t{in->id})
        .text(in->sc.name)
        .integer(std::uint64_t{in->sc.seed})
        .number(mean_error)
        .integer(std::uint64_t{in->rt_sched->reports()})
        .integer(std::uint64_t{in->rt_sched->missed()})
        .integer(applied)
        .integer(held)
        .integer(fallback)
        .integer(dmiss)
        .end();
  }
  csv.close();
  report::CsvWriter lat(opt_.out / "latency.csv");
  lat.text("latency_s").end();
  for (const double l : all_latencies_) lat.number(l).end();
  lat.close();
}

// Every executor of the process shares its timing: all are degraded.
void ExecutorNode::degrade(double t, const std::string& why) {
  bool first = true;
  for (auto& in : fleet_) {
    first = first && in->ex->record().verdict.valid();
    in->ex->mark_degraded(kernel::from_seconds(t), why);
  }
  if (first) ctx_->status().set(msg::ComponentState::degraded, t, why);
}

std::optional<node::Node::Problem> ExecutorNode::problem() const {
  const sim::Verdict* worst = nullptr;
  for (const auto& in : fleet_) {
    const auto& v = in->ex->record().verdict;
    if (!v.valid() && (worst == nullptr || v.kind > worst->kind)) worst = &v;
  }
  if (worst == nullptr) return std::nullopt;
  return Problem{worst->kind == sim::Verdict::Kind::diverged ? node::NodeOutcome::diverged
                                                             : node::NodeOutcome::degraded,
                 worst->reason};
}

void ExecutorNode::shutdown(node::NodeContext&) {
  // The desk's thread and the middleware's listeners go before the ports they feed.
  desk_.reset();
}

}  // namespace fbsched::nodes
