#include "fbsched/component/executor.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "fbsched/component/dds_ports.hpp"
#include "fbsched/component/policies.hpp"
#include "fbsched/component/trace_publisher.hpp"

namespace fbsched::component {
int run_executor(const ExecutorOptions& opt, transport::Participant& participant,
                 const std::string& id) {
  const config::Scenario sc = opt.run.load();
  const auto policy = policy_registry().create(sc.scheduler.policy);  // validates the name
  const bool fs = policy->invoked();
  const bool truth = policy->needs_truth();
  if (sc.tasks.size() > msg::kMaxTasks)
    throw std::runtime_error("scenario has " + std::to_string(sc.tasks.size()) +
                             " tasks; the wire limit is " + std::to_string(msg::kMaxTasks));

  StatusReporter status(participant, id, msg::ComponentKind::executor);
  status.set(msg::ComponentState::starting, 0.0, "executor " + std::to_string(opt.executor_id));

  DdsPlantPort plant(participant, opt.executor_id, opt.plant_timeout);
  std::unique_ptr<DdsSchedulerPort> scheduler;
  if (fs)
    scheduler = std::make_unique<DdsSchedulerPort>(participant, opt.executor_id,
                                                   opt.scheduler_timeout, truth);
  // The logger's streams are written from their own threads: the lockstep
  // loop waits only for the plant and the scheduler.
  TracePublisher traces(participant, opt.executor_id);
  auto time = participant.create_writer<msg::TimeControl>(transport::topics::time_control);
  auto peers = participant.create_reader<msg::ComponentStatus>(transport::topics::component_status);

  // Every peer must be there before virtual time starts, or the run is not the scenario's.
  const auto need = [&](bool ok, const std::string& what) {
    if (!ok) {
      status.set(msg::ComponentState::failed, 0.0, "no " + what);
      throw std::runtime_error(
          "no " + what + " appeared within " + std::to_string(opt.peer_timeout) + " s (domain " +
          std::to_string(participant.domain_id()) + ", vendor " + participant.vendor() + ")");
    }
  };
  const auto secs = std::chrono::duration<double>(opt.peer_timeout);
  // The logger says `ready` once its own readers have matched every trace
  // writer, so no trace sample can go to a half-discovered reader.
  bool logger_ready = false;
  const auto logger_listening = [&] {
    logger_ready =
        logger_in_state(peers, {msg::ComponentState::ready, msg::ComponentState::running}) ||
        logger_ready;
    return logger_ready;
  };
  need(wait_until([&] { return plant.connected(); }, secs),
       "plant (topics fbsched/plant_sample_request, fbsched/plant_output)");
  if (scheduler)
    need(wait_until([&] { return scheduler->connected(); }, secs),
         "scheduler (topics fbsched/utilisation_report, fbsched/period_command)");
  if (opt.require_logger)
    need(wait_until(
             [&] { return traces.connected() && time.matched_count() > 0 && logger_listening(); },
             secs),
         "logger (topics fbsched/invocation_record, fbsched/job_statistics, fbsched/job_events)");
  need(plant.handshake(opt.peer_timeout), "answer from the plant to the start-up handshake");
  if (scheduler)
    need(scheduler->handshake(opt.peer_timeout),
         "answer from the scheduler to the start-up handshake");
  if (stop_requested()) return 130;

  sim::Executor ex(sc, plant, scheduler.get(), {fs, true});
  if (scheduler) scheduler->attach(ex);
  const auto write = [&](auto& writer, const auto& m, const char* what) {
    if (auto st = writer.write(m); !st)
      throw std::runtime_error(std::string("publishing ") + what + ": " + st.message());
  };
  traces.attach(ex, sc, [&](const sim::Invocation& inv) {
    if (inv.outcome != sim::Invocation::Outcome::Applied)
      status.set(msg::ComponentState::degraded, kernel::to_seconds(inv.t),
                 "scheduler: no valid command, fallback");
  });

  msg::TimeControl tc;
  tc.executor_id = opt.executor_id;
  tc.kind = msg::TimeControlKind::run_start;
  tc.horizon = sc.duration;
  tc.run_id = sc.name.substr(0, msg::kMaxName);
  tc.wall_ns = wall_ns();
  write(time, tc, "run start");
  status.set(msg::ComponentState::running, 0.0);

  // Lockstep, optionally paced: one window at a time.
  const std::int64_t start_wall = wall_ns();
  const kernel::Time step = kernel::from_seconds(sc.window);
  for (kernel::Time t = step; ex.now() < ex.end(); t += step) {
    if (stop_requested()) {
      tc.kind = msg::TimeControlKind::run_abort;
      tc.virtual_time = kernel::to_seconds(ex.now());
      tc.message = "stopped by signal";
      (void)time.write(tc);
      status.set(msg::ComponentState::stopped, tc.virtual_time, "stopped by signal");
      return 130;
    }
    if (opt.speed > 0.0) {
      const auto due = start_wall + static_cast<std::int64_t>(static_cast<double>(t) / opt.speed);
      while (wall_ns() < due && !stop_requested())
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ex.run_until(t);
    if (scheduler && scheduler->degraded_changed()) {
      if (scheduler->alive())
        status.set(msg::ComponentState::running, kernel::to_seconds(ex.now()), "scheduler is back");
    }
    status.progress(kernel::to_seconds(ex.now()));
  }
  ex.finish();
  const double run_wall = static_cast<double>(wall_ns() - start_wall) * 1e-9;

  // The job log and the totals, then the end with the counts.
  traces.finish(ex, sc, tc);
  tc.kind = msg::TimeControlKind::run_end;
  tc.seq = 1;
  tc.virtual_time = sc.duration;
  tc.wall_ns = wall_ns();
  write(time, tc, "run end");

  const double wall = static_cast<double>(wall_ns() - start_wall) * 1e-9;
  char text[200];
  std::snprintf(
      text, sizeof text,
      "done: %.3f s virtual in %.3f s wall (%.3f s with the traces sent), %llu plant round trips, "
      "%llu scheduler round trips",
      sc.duration, run_wall, wall, static_cast<unsigned long long>(plant.round_trips()),
      static_cast<unsigned long long>(scheduler ? scheduler->round_trips() : 0));
  status.set(msg::ComponentState::stopping, sc.duration, text);

  // Leave only after the logger has its data (its status says stopped), so
  // no reliable sample is dropped with our writers.
  if (opt.require_logger) {
    const bool done = wait_for_logger_done(peers, std::chrono::duration<double>(opt.peer_timeout));
    if (!done && !stop_requested())
      std::fprintf(stderr,
                   "fbsched-executor: warning: the logger did not confirm the end of the run\n");
  }
  status.set(msg::ComponentState::stopped, sc.duration, text);
  return 0;
}

}  // namespace fbsched::component
