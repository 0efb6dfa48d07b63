// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sched/host.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

namespace fbsched::sched {

SchedulerHost::SchedulerHost(const PolicyRegistry& registry, PolicySpec spec)
    : registry_(registry),
      spec_(std::move(spec)),
      // Fails here, not at the first report, on an unknown policy or a bad table.
      spare_(registry_.create(spec_)),
      needs_truth_(spare_->needs_truth()),
      invoked_(spare_->invoked()) {}

SchedulerHost::PerExecutor& SchedulerHost::executor(std::uint32_t id) {
  auto& x = executors_[id];
  if (!x.policy) {
    // The checking instance serves the first executor: creating a policy may
    // load a table, and an in-process run has exactly one executor.
    x.policy = spare_ ? std::move(spare_) : registry_.create(spec_);
  }
  return x;
}

void SchedulerHost::on_report(HostReport report, std::vector<Decision>& out) {
  auto& x = executor(report.executor_id);
  if (x.answered && report.seq <= x.last_seq) {
    // An older seq sent later is a new run of that executor (restarted);
    // sent earlier, it is a replay (transient-local) or a duplicate.
    if (report.seq == x.last_seq && report.sent_ns == x.last_sent) {
      // The newest report, sent again: its answer is asked for again.
      ++repeats_;
      Decision& d = out.emplace_back();
      d.executor_id = report.executor_id;
      d.seq = report.seq;
      d.report_sent_ns = report.sent_ns;
      d.repeat = true;
      return;
    }
    if (report.sent_ns <= x.last_sent) {
      ++ignored_;
      return;
    }
    ++restarts_;
    x.policy->reset();
    x.waiting.clear();
    // The new run is judged on its own seqs: the next report, sent before
    // this one is answered (truth pending), must not look like another restart.
    x.answered = false;
  } else if (!x.answered && report.sent_ns < x.last_sent) {
    ++ignored_;  // sent before a report already taken: a replay
    return;
  }
  if (!needs_truth_) {
    x.last_sent = report.sent_ns;
    decide(x, report, nullptr, out);
    return;
  }
  if (const auto w = x.waiting.find(report.seq);
      w != x.waiting.end() && w->second.sent_ns >= report.sent_ns) {
    ++ignored_;  // a duplicate of a report still waiting for its truth
    return;
  }
  x.last_sent = report.sent_ns;
  if (const auto t = x.truth.find(report.seq); t != x.truth.end()) {
    const Truth truth{t->second.control_exec, t->second.others_utilisation};
    x.truth.erase(x.truth.begin(), std::next(t));
    decide(x, report, &truth, out);
    return;
  }
  x.waiting.insert_or_assign(report.seq, std::move(report));
}

void SchedulerHost::on_truth(HostTruth truth, std::vector<Decision>& out) {
  if (!needs_truth_) return;
  auto& x = executor(truth.executor_id);
  const auto w = x.waiting.find(truth.seq);
  if (w == x.waiting.end()) {
    x.truth.insert_or_assign(truth.seq, std::move(truth));
    return;
  }
  // Truth older than this report can pair with nothing any more.
  x.truth.erase(x.truth.begin(), x.truth.upper_bound(truth.seq));
  const Truth t{std::move(truth.control_exec), truth.others_utilisation};
  const HostReport r = std::move(w->second);
  x.waiting.erase(w);
  decide(x, r, &t, out);
}

void SchedulerHost::decide(PerExecutor& x, const HostReport& r, const Truth* truth,
                           std::vector<Decision>& out) {
  Observation obs;
  obs.seq = r.seq;
  obs.time = r.time;
  obs.measured_utilisation = r.measured_utilisation;
  obs.periods = r.periods;
  obs.exec_times = r.exec_times;
  obs.load_utilisation = r.load_utilisation;
  obs.truth = truth;
  Decision& d = out.emplace_back();
  d.executor_id = r.executor_id;
  d.seq = r.seq;
  d.periods.assign(r.periods.size(), 0.0);
  x.policy->decide(obs, d.periods);
  d.eta = r.periods.empty() || r.periods[0] == 0.0 ? 1.0 : d.periods[0] / r.periods[0];
  d.report_sent_ns = r.sent_ns;
  // A late truth may complete an older report after a newer one: the newest
  // answered seq is what later reports are judged against.
  x.last_seq = x.answered ? std::max(x.last_seq, r.seq) : r.seq;
  x.answered = true;
  x.last_sent = std::max(x.last_sent, r.sent_ns);
  ++decisions_;
}

std::size_t SchedulerHost::executors_alive(std::int64_t now_ns, std::int64_t within_ns) const {
  std::size_t alive = 0;
  for (const auto& [id, x] : executors_)
    if (now_ns - x.last_sent < within_ns) ++alive;
  return alive;
}

}  // namespace fbsched::sched
