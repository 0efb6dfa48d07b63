// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/executor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace fbsched::sim {

namespace {
constexpr std::uint64_t kNoiseStream = 1000;
}

std::string_view to_string(Verdict::Kind k) noexcept {
  switch (k) {
    case Verdict::Kind::valid:
      return "valid";
    case Verdict::Kind::degraded:
      return "degraded";
    case Verdict::Kind::diverged:
      return "diverged";
  }
  return "?";
}

void Verdict::mark(Kind k, double t, std::string why) {
  if (k == Kind::valid || static_cast<int>(k) <= static_cast<int>(kind)) return;
  kind = k;
  at = t;
  reason = std::move(why);
}

std::vector<kernel::TaskParams> Executor::task_params(const config::Scenario& sc, bool fs) {
  std::vector<kernel::TaskParams> out;
  for (const auto& t : sc.tasks)
    out.push_back({t.name, t.priority, kernel::from_seconds(t.period), 0});
  if (fs)
    out.push_back({"FS", sc.scheduler.priority, kernel::from_seconds(sc.scheduler.period), 0});
  return out;
}

Executor::Executor(const config::Scenario& sc, PlantPort& plant, SchedulerPort* scheduler,
                   ExecutorSettings settings)
    : sc_(sc),
      plant_(plant),
      scheduler_(scheduler),
      settings_(settings),
      target_(sc.make_target()),
      kernel_(task_params(sc, settings.fs_task), sc.scheduling, *this, sc.set_period),
      fs_(settings.fs_task ? sc.tasks.size() : kernel_.size()),
      noise_(sc.seed, kNoiseStream),
      ref_(target_->dimension()),
      accept_({}, {settings.realtime, settings.fallback_after, {}, {}}),
      end_(kernel::from_seconds(sc.duration)),
      window_(kernel::from_seconds(sc.window)) {
  if (settings.fs_task && scheduler == nullptr)
    throw std::invalid_argument("executor: an FS task needs a scheduler port");
  kernel_.set_logging(settings.log_jobs);
  control_slot_.assign(sc.tasks.size(), -1);
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const auto& t = sc.tasks[i];
    h_.push_back(t.period);
    exec_.emplace_back(t.exec, sc.seed, i + 1);
    pid_.emplace_back(t.pid);
    if (t.kind == config::TaskKind::control) {
      control_slot_[i] = static_cast<int>(control_.size());
      control_.push_back(i);
    }
  }
  loop_error_.assign(sc.loops.size(), 0.0);
  last_exec_.assign(sc.tasks.size(), 0.0);
  done_exec_.assign(sc.tasks.size(), 0.0);
  done_jobs_.assign(sc.tasks.size(), 0);
  last_sample_.assign(sc.tasks.size(), -1);
  u_.assign(sc.tasks.size(), 0.0);
  std::vector<double> h_max;
  AcceptanceSettings accepting{
      settings.realtime, settings.fallback_after, {}, settings.bound_schedulers};
  for (const std::size_t i : control_) {
    h_max.push_back(sc.tasks[i].h_max);
    accepting.h_min.push_back(sc.tasks[i].h_min);
  }
  accept_ = CommandAcceptance(std::move(h_max), std::move(accepting));
  // The record's size is known: reserving it keeps its growth off the hot path.
  if (sc.scheduler.period > 0 && sc.duration > 0)
    record_.invocations.reserve(static_cast<std::size_t>(sc.duration / sc.scheduler.period) + 2);
  if (sc.window > 0) record_.windows.reserve(static_cast<std::size_t>(sc.duration / sc.window) + 2);
}

kernel::Time Executor::on_arrival(std::size_t task, std::uint64_t, kernel::Time t) {
  if (task == fs_) return kernel::from_seconds(sc_.scheduler.exec_time);
  const double c = exec_[task].draw(kernel::to_seconds(t));
  last_exec_[task] = c;
  return kernel::from_seconds(c);
}

void Executor::on_start(std::size_t task, const kernel::Job&, kernel::Time t) {
  if (task == fs_) {
    Report r;
    r.seq = seq_;
    r.t = t;
    double u = 0.0;
    const double now = kernel::to_seconds(t);
    for (std::size_t i = 0; i < sc_.tasks.size(); ++i) {
      u += last_exec_[i] / h_[i];
      if (control_slot_[i] >= 0) {
        r.periods.push_back(h_[i]);
        r.truth.control_exec.push_back(last_exec_[i]);
        // The kernel's measurement: jobs completed since the previous invocation.
        r.exec_times.push_back(done_jobs_[i] > 0 ? done_exec_[i] / done_jobs_[i] : 0.0);
        done_exec_[i] = 0.0;
        done_jobs_[i] = 0;
      } else {
        r.truth.others_utilisation += last_exec_[i] / h_[i];
        r.load_utilisation += exec_[i].profile().mean_at(now) / h_[i];
      }
    }
    // The noise stream is drawn at every invocation, r = 0 included, so
    // runs that differ only in r see the same execution times.
    const double delta = sc_.utilisation_noise * noise_.normal();
    r.measured_utilisation = std::clamp(u + delta, 0.0, 1.0);
    const Answer answer = scheduler_->decide(r, accept_);

    Invocation inv;
    inv.seq = seq_;
    inv.t = t;
    inv.measured_utilisation = r.measured_utilisation;
    const Time span = t - last_fs_;
    inv.actual_utilisation =
        seq_ == 0 || span <= 0
            ? std::numeric_limits<double>::quiet_NaN()
            : static_cast<double>(kernel_.busy() - last_fs_busy_) / static_cast<double>(span);
    inv.outcome = accept_.resolve(answer);
    if (inv.outcome == Invocation::Outcome::no_answer ||
        inv.outcome == Invocation::Outcome::rejected)  // the result is no longer the policy's
      record_.verdict.mark(
          Verdict::Kind::degraded, kernel::to_seconds(t),
          "scheduler: no valid command at invocation " + std::to_string(seq_) + ", fallback");
    if (inv.outcome == Invocation::Outcome::applied) {
      pending_ = answer.command->periods;
      inv.commanded_by = answer.command->sender;
    } else if (inv.outcome == Invocation::Outcome::held) {
      pending_ = r.periods;
    } else {
      // Fallback: overloaded, stretch every control period to h_max; otherwise hold.
      pending_ = r.periods;
      if (r.measured_utilisation > sc_.scheduler.policy.u_ref)
        for (std::size_t k = 0; k < control_.size(); ++k)
          pending_[k] = sc_.tasks[control_[k]].h_max;
    }
    inv.periods = pending_;
    record_.invocations.push_back(std::move(inv));
    last_fs_ = t;
    last_fs_busy_ = kernel_.busy();
    ++seq_;
    return;
  }
  const int slot = control_slot_[task];
  if (slot < 0) return;
  const auto& spec = sc_.tasks[task];
  const double y = plant_.sample(spec.loop, t);
  target_->at(kernel::to_seconds(t), ref_.data());
  check_tracking(spec.loop, y, t);
  // h: the assigned period, or the interval since this task's previous sample
  // (the assigned period at the first job, or if no time has passed).
  double h = h_[task];
  if (spec.pid.h == core::PidPeriod::measured) {
    if (last_sample_[task] >= 0 && t > last_sample_[task])
      h = kernel::to_seconds(t - last_sample_[task]);
    last_sample_[task] = t;
  }
  u_[task] = pid_[task].step(ref_[spec.loop], y, h);
}

void Executor::on_finish(std::size_t task, const kernel::Job& job, kernel::Time t) {
  if (task == fs_) {
    for (std::size_t k = 0; k < control_.size(); ++k) {
      const std::size_t i = control_[k];
      h_[i] = pending_[k];
      kernel_.set_period(i, kernel::from_seconds(h_[i]));
    }
    Invocation& inv = record_.invocations.back();
    inv.applied_at = t;
    if (invocation_hook_) invocation_hook_(inv);
    return;
  }
  if (control_slot_[task] >= 0) {
    done_exec_[task] += kernel::to_seconds(job.exec);
    ++done_jobs_[task];
    plant_.actuate(sc_.tasks[task].loop, t, u_[task]);
  }
}

// ERR from the latest sample of every loop: the run has stopped tracking when
// it leaves the scenario's bound, or when a sample is not a number at all.
void Executor::check_tracking(std::size_t loop, double y, Time t) {
  if (diverged()) return;
  loop_error_[loop] = ref_[loop] - y;
  double e2 = 0.0;
  for (const double e : loop_error_) e2 += e * e;
  const double err = std::sqrt(e2);
  if (std::isfinite(y) && err <= sc_.diverge_above) return;
  if (std::isfinite(y)) {
    record_.verdict.mark(Verdict::Kind::diverged, kernel::to_seconds(t),
                         divergence_reason(kernel::to_seconds(t), err, sc_.diverge_above));
    return;
  }
  char why[160];
  std::snprintf(why, sizeof why, "diverged at t = %.6f s: the sample of loop %zu is not finite",
                kernel::to_seconds(t), loop);
  record_.verdict.mark(Verdict::Kind::diverged, kernel::to_seconds(t), why);
}

std::string divergence_reason(double t, double err, double bound) {
  char why[160];
  std::snprintf(why, sizeof why,
                "diverged at t = %.6f s: tracking error %.4g m above the bound %.4g m "
                "(metrics.diverge_above)",
                t, err, bound);
  return why;
}

void Executor::mark_degraded(Time t, std::string why) {
  record_.verdict.mark(Verdict::Kind::degraded, kernel::to_seconds(t), std::move(why));
}

void Executor::run_until(Time t) {
  if (diverged()) return;
  t = std::min(t, end_);
  while (next_window_ < t) {
    const Time t0 = next_window_;
    const Time t1 = std::min(end_, t0 + window_);
    if (t1 > t) {  // part of a window: it is recorded when it completes
      kernel_.run_until(t);
      if (diverged()) end_ = t;  // the run ends here, in this window
      return;
    }
    kernel_.run_until(t1);
    Window w{t0,
             t1,
             static_cast<double>(kernel_.busy() - window_busy_) / static_cast<double>(t1 - t0),
             {}};
    for (std::size_t i = 0; i < sc_.tasks.size(); ++i)
      w.missed.push_back(kernel_.stats(i).deadline_misses);
    window_busy_ = kernel_.busy();
    next_window_ = t1;
    record_.windows.push_back(std::move(w));
    if (window_hook_) window_hook_(record_.windows.size() - 1, record_.windows.back());
    if (diverged()) {  // the run ends with this window
      end_ = t1;
      return;
    }
  }
}

void Executor::finish() {
  if (finished_) return;
  run_until(end_);
  finished_ = true;
  kernel_.finalize();
  for (std::size_t i = 0; i < sc_.tasks.size(); ++i) {
    const auto& st = kernel_.stats(i);
    record_.totals.push_back({st.arrivals, st.completed, st.deadline_misses});
  }
  record_.jobs = kernel_.log();
  record_.rejected = accept_.rejected();
  record_.foreign = accept_.foreign();
  record_.reached = end_;
  plant_.finish(end_);
}

void Executor::run() {
  finish();
}

}  // namespace fbsched::sim
