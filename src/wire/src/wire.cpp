// SPDX-License-Identifier: Apache-2.0
#include "fbsched/wire/wire.hpp"

#include <algorithm>
#include <stdexcept>

namespace fbsched::wire {

msg::UtilisationReport to_msg(std::uint32_t executor_id, const sim::Report& r,
                              std::int64_t now_ns) {
  msg::UtilisationReport m;
  m.executor_id = executor_id;
  m.seq = to_wire_seq(r.seq);
  m.virtual_time = kernel::to_seconds(r.t);
  m.measured_utilisation = r.measured_utilisation;
  m.periods = r.periods;
  m.wall_ns = now_ns;
  m.exec_times = r.exec_times;
  m.load_utilisation = r.load_utilisation;
  return m;
}

msg::TrueExecutionTimes truth_msg(std::uint32_t executor_id, const sim::Report& r) {
  return {executor_id, to_wire_seq(r.seq), kernel::to_seconds(r.t), r.truth.control_exec,
          r.truth.others_utilisation};
}

std::optional<sched::HostReport> from_msg(const msg::UtilisationReport& m) {
  const auto j = from_wire_seq(m.seq);
  if (!j) return std::nullopt;
  return sched::HostReport{m.executor_id, *j,        m.virtual_time, m.measured_utilisation,
                           m.periods,     m.wall_ns, m.exec_times,   m.load_utilisation};
}

std::optional<sched::HostTruth> from_msg(const msg::TrueExecutionTimes& m) {
  const auto j = from_wire_seq(m.seq);
  if (!j) return std::nullopt;
  return sched::HostTruth{m.executor_id, *j, m.execution_times, m.others_utilisation};
}

msg::PeriodCommand to_msg(const sched::Decision& d, const std::string& policy, std::int64_t now_ns,
                          const std::string& scheduler_id) {
  msg::PeriodCommand c;
  c.executor_id = d.executor_id;
  c.seq = to_wire_seq(d.seq);
  c.periods = d.periods;
  c.eta = d.eta;
  c.report_wall_ns = d.report_sent_ns;
  c.wall_ns = now_ns;
  c.policy = policy.substr(0, msg::kMaxName);
  c.scheduler_id = scheduler_id.substr(0, msg::kMaxName);
  return c;
}

msg::PeriodCommand probe_answer(const msg::UtilisationReport& probe, const std::string& policy,
                                std::int64_t now_ns, const std::string& scheduler_id) {
  // The same periods back, under the probe's seq: proof both directions carry data.
  msg::PeriodCommand c =
      to_msg(sched::Decision{probe.executor_id, 0, probe.periods, 1.0, probe.wall_ns}, policy,
             now_ns, scheduler_id);
  c.seq = kProbeSeq;
  return c;
}

std::optional<sim::Command> from_msg(const msg::PeriodCommand& m) {
  const auto j = from_wire_seq(m.seq);
  if (!j) return std::nullopt;
  return sim::Command{*j, m.periods, m.scheduler_id};
}

msg::PlantSampleRequest to_msg(const sim::SampleRequest& r) {
  msg::PlantSampleRequest m;
  m.executor_id = r.executor_id;
  m.loop_id = r.loop;
  m.seq = r.seq;
  m.virtual_time = kernel::to_seconds(r.t);
  m.actuation_seq = r.actuation_seq;
  if (r.carried) {
    m.carried_seq = r.carried->seq;
    m.carried_time = kernel::to_seconds(r.carried->t);
    m.carried_u = {r.carried->u};
  }
  return m;
}

sim::SampleRequest from_msg(const msg::PlantSampleRequest& m) {
  sim::SampleRequest r{m.executor_id,   m.loop_id,   m.seq, kernel::from_seconds(m.virtual_time),
                       m.actuation_seq, std::nullopt};
  if (m.carried_seq != 0)
    r.carried = sim::Actuation{m.executor_id, m.loop_id, m.carried_seq,
                               kernel::from_seconds(m.carried_time),
                               m.carried_u.empty() ? 0.0 : m.carried_u[0]};
  return r;
}

msg::ActuatorCommand to_msg(const sim::Actuation& a, std::int64_t now_ns) {
  return {a.executor_id, a.loop, a.seq, kernel::to_seconds(a.t), {a.u}, now_ns};
}

sim::Actuation from_msg(const msg::ActuatorCommand& m) {
  return {m.executor_id, m.loop_id, m.seq, kernel::from_seconds(m.virtual_time),
          m.u.empty() ? 0.0 : m.u[0]};
}

msg::PlantOutput to_msg(const sim::SampleAnswer& a, std::int64_t now_ns) {
  // No state: a lockstep answer is the output at the requested instant.
  return {a.executor_id, a.loop, a.request_seq, kernel::to_seconds(a.t), {}, {a.y}, now_ns};
}

msg::InvocationRecord to_msg(std::uint32_t executor_id, const sim::Invocation& inv) {
  msg::InvocationRecord m;
  m.executor_id = executor_id;
  m.seq = inv.seq;
  m.t_ns = inv.t;
  m.measured_utilisation = inv.measured_utilisation;
  m.actual_utilisation = inv.actual_utilisation;
  m.outcome = static_cast<std::uint32_t>(inv.outcome);
  m.periods = inv.periods;
  m.applied_ns = inv.applied_at;
  m.commanded_by = inv.commanded_by.substr(0, msg::kMaxName);
  return m;
}

sim::Invocation from_msg(const msg::InvocationRecord& m) {
  sim::Invocation v;
  v.seq = m.seq;
  v.t = m.t_ns;
  v.measured_utilisation = m.measured_utilisation;
  v.actual_utilisation = m.actual_utilisation;
  v.periods = m.periods;
  v.outcome = static_cast<sim::Invocation::Outcome>(m.outcome);
  v.applied_at = m.applied_ns;
  v.commanded_by = m.commanded_by;
  return v;
}

msg::JobStatistics window_msg(std::uint32_t executor_id, std::uint64_t k, const sim::Window& w,
                              const config::Scenario& sc, const kernel::Kernel& kernel) {
  msg::JobStatistics m;
  m.executor_id = executor_id;
  m.seq = k;
  m.virtual_time = kernel::to_seconds(w.t1);
  m.busy_fraction = w.busy_fraction;
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const auto& st = kernel.stats(i);
    m.tasks.push_back({static_cast<std::uint32_t>(i), sc.tasks[i].name.substr(0, msg::kMaxName),
                       st.arrivals, st.completed, w.missed[i]});
  }
  return m;
}

msg::JobStatistics totals_msg(std::uint32_t executor_id, const sim::ExecutorRecord& rec,
                              const config::Scenario& sc, double busy_fraction) {
  msg::JobStatistics m;
  m.executor_id = executor_id;
  m.seq = rec.windows.size();
  m.virtual_time = sc.duration;
  m.busy_fraction = busy_fraction;
  for (std::size_t i = 0; i < sc.tasks.size(); ++i)
    m.tasks.push_back({static_cast<std::uint32_t>(i), sc.tasks[i].name.substr(0, msg::kMaxName),
                       rec.totals[i].arrivals, rec.totals[i].completed,
                       rec.totals[i].deadline_misses});
  return m;
}

sim::WindowSample from_msg(const msg::JobStatistics& m) {
  sim::WindowSample w;
  w.k = m.seq;
  w.busy_fraction = m.busy_fraction;
  for (const auto& t : m.tasks) w.tasks.push_back({t.released, t.completed, t.missed});
  return w;
}

std::vector<msg::JobEventBatch> job_batches(std::uint32_t executor_id,
                                            std::span<const kernel::JobEvent> jobs,
                                            std::size_t per_batch, std::uint64_t first_seq) {
  if (per_batch == 0 || per_batch > msg::kMaxJobEvents)
    throw std::invalid_argument("job_batches: " + std::to_string(per_batch) +
                                " entries a batch (1 to " + std::to_string(msg::kMaxJobEvents) +
                                ")");
  std::vector<msg::JobEventBatch> out;
  for (std::size_t i = 0; i < jobs.size(); i += per_batch) {
    msg::JobEventBatch b;
    b.executor_id = executor_id;
    b.seq = first_seq + out.size();
    for (std::size_t k = i; k < std::min(jobs.size(), i + per_batch); ++k)
      b.events.push_back(
          {jobs[k].t, jobs[k].task, jobs[k].job, static_cast<std::uint32_t>(jobs[k].kind)});
    out.push_back(std::move(b));
  }
  return out;
}

sim::JobBatch from_msg(const msg::JobEventBatch& m) {
  sim::JobBatch b;
  b.seq = m.seq;
  for (const auto& e : m.events)
    b.events.push_back({e.t_ns, e.task, e.job, static_cast<kernel::EventKind>(e.kind)});
  return b;
}

msg::PlantTrace to_msg(const sim::GridBlock& g) {
  return {g.executor_id, g.loop, g.first, kernel::to_seconds(g.grid_period), g.values};
}

sim::GridBlock from_msg(const msg::PlantTrace& m) {
  return {m.executor_id, m.loop_id, m.first, kernel::from_seconds(m.grid_period), m.outputs};
}

namespace {
// A trace primer: the executor's id, kPrimerSeq in the sequence field, nothing else.
template <class M>
M primer(std::uint32_t executor_id, std::uint64_t M::*seq) {
  M m{};
  m.executor_id = executor_id;
  m.*seq = kPrimerSeq;
  return m;
}
}  // namespace

msg::InvocationRecord invocation_primer(std::uint32_t executor_id) {
  return primer(executor_id, &msg::InvocationRecord::seq);
}

msg::JobStatistics window_primer(std::uint32_t executor_id) {
  return primer(executor_id, &msg::JobStatistics::seq);
}

msg::JobEventBatch job_events_primer(std::uint32_t executor_id) {
  return primer(executor_id, &msg::JobEventBatch::seq);
}

msg::PlantTrace plant_trace_primer(std::uint32_t executor_id) {
  return primer(executor_id, &msg::PlantTrace::first);
}

void set_counts(msg::TimeControl& end, const sim::ExecutorRecord& rec) {
  end.invocations = rec.invocations.size();
  end.job_events = rec.jobs.size();
  end.rejected_commands = rec.rejected;
  end.foreign_commands = rec.foreign;
  end.verdict = static_cast<std::uint32_t>(rec.verdict.kind);
  if (!rec.verdict.valid()) {
    end.message = rec.verdict.reason.substr(0, msg::kMaxText);
    end.verdict_at = rec.verdict.at;
  }
}

sim::RunEnd run_end(const msg::TimeControl& m) {
  sim::RunEnd e{m.invocations, m.job_events, m.rejected_commands, m.foreign_commands, {}, 0};
  if (m.verdict == 1 || m.verdict == 2) {
    e.verdict.at = m.verdict_at;
    e.verdict.kind = m.verdict == 2 ? sim::Verdict::Kind::diverged : sim::Verdict::Kind::degraded;
    e.verdict.reason = m.message;
  }
  e.reached = kernel::from_seconds(m.virtual_time);
  return e;
}

}  // namespace fbsched::wire
