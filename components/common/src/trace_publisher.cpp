#include "fbsched/component/trace_publisher.hpp"

#include <stdexcept>

namespace fbsched::component {
namespace {

constexpr std::size_t kJobBatch = msg::kMaxJobEvents;

msg::JobStatistics window_message(std::uint32_t executor_id, std::uint64_t seq,
                                  const sim::Window& w, const config::Scenario& sc,
                                  const kernel::Kernel& k) {
  msg::JobStatistics m;
  m.executor_id = executor_id;
  m.seq = seq;
  m.virtual_time = kernel::to_seconds(w.t1);
  m.busy_fraction = w.busy_fraction;
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const auto& st = k.stats(i);
    m.tasks.push_back({static_cast<std::uint32_t>(i), sc.tasks[i].name.substr(0, msg::kMaxName),
                       st.arrivals, st.completed, w.missed[i]});
  }
  return m;
}

}  // namespace

TracePublisher::TracePublisher(transport::Participant& p, std::uint32_t executor_id)
    : id_(executor_id),
      invocations_(p.create_writer<msg::InvocationRecord>(transport::topics::invocation_record)),
      windows_(p.create_writer<msg::JobStatistics>(transport::topics::job_statistics)),
      jobs_(p.create_writer<msg::JobEventBatch>(transport::topics::job_events)) {}

bool TracePublisher::connected() const {
  return invocations_.matched_count() > 0 && windows_.matched_count() > 0 &&
         jobs_.matched_count() > 0;
}

void TracePublisher::attach(sim::Executor& ex, const config::Scenario& sc,
                            std::function<void(const sim::Invocation&)> on_invocation) {
  ex.on_invocation([this, f = std::move(on_invocation)](const sim::Invocation& inv) {
    msg::InvocationRecord m;
    m.executor_id = id_;
    m.seq = inv.seq;
    m.t_ns = inv.t;
    m.measured_utilisation = inv.measured_utilisation;
    m.actual_utilisation = inv.actual_utilisation;
    m.outcome = static_cast<std::uint32_t>(inv.outcome);
    m.periods = inv.periods;
    m.applied_ns = inv.applied_at;
    invocations_.push(std::move(m));
    if (f) f(inv);
  });
  ex.on_window([this, &ex, &sc](std::size_t k, const sim::Window& w) {
    windows_.push(window_message(id_, k, w, sc, ex.kernel()));
  });
}

void TracePublisher::finish(const sim::Executor& ex, const config::Scenario& sc,
                            msg::TimeControl& end) {
  const auto& rec = ex.record();
  msg::JobEventBatch batch;
  batch.executor_id = id_;
  for (std::size_t i = 0; i < rec.jobs.size(); i += kJobBatch) {
    batch.events.clear();
    for (std::size_t k = i; k < std::min(rec.jobs.size(), i + kJobBatch); ++k) {
      const auto& e = rec.jobs[k];
      batch.events.push_back({e.t, e.task, e.job, static_cast<std::uint32_t>(e.kind)});
    }
    jobs_.push(batch);
    ++batch.seq;
  }
  msg::JobStatistics totals;
  totals.executor_id = id_;
  totals.seq = rec.windows.size();  // one past the last window: the totals after the run
  totals.virtual_time = sc.duration;
  totals.busy_fraction = static_cast<double>(ex.kernel().busy()) / static_cast<double>(ex.end());
  for (std::size_t i = 0; i < sc.tasks.size(); ++i)
    totals.tasks.push_back({static_cast<std::uint32_t>(i),
                            sc.tasks[i].name.substr(0, msg::kMaxName), rec.totals[i].arrivals,
                            rec.totals[i].completed, rec.totals[i].deadline_misses});
  windows_.push(std::move(totals));
  // Everything the logger counts must be out before the end announces the counts.
  for (auto st : {invocations_.flush(std::chrono::seconds(10)),
                  windows_.flush(std::chrono::seconds(10)), jobs_.flush(std::chrono::seconds(10))})
    if (!st) throw std::runtime_error("publishing the run's traces: " + st.message());
  end.invocations = rec.invocations.size();
  end.job_events = rec.jobs.size();
  end.rejected_commands = rec.rejected;
  end.foreign_commands = rec.foreign;
}

}  // namespace fbsched::component
