// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/trace_publisher.hpp"

#include <cstdio>
#include <span>

#include "fbsched/wire/wire.hpp"

namespace fbsched::nodes {
namespace {
// In process a write is a copy into the reader's queue: no thread needed.
bool threaded(node::NodeContext& ctx) {
  return ctx.participant().vendor() != "inproc";
}
// Half the writer's history: the pacing window of AsyncWriter.
std::int32_t window(node::NodeContext& ctx, std::string_view topic) {
  return ctx.participant().qos().for_topic(topic).writer_depth / 2;
}
}  // namespace

TracePublisher::TracePublisher(node::NodeContext& ctx, std::uint32_t executor_id)
    : ctx_(ctx),
      id_(executor_id),
      invocations_(ctx.writer<msg::InvocationRecord>(transport::topics::invocation_record),
                   threaded(ctx), window(ctx, transport::topics::invocation_record)),
      windows_(ctx.writer<msg::JobStatistics>(transport::topics::job_statistics), threaded(ctx),
               window(ctx, transport::topics::job_statistics)),
      jobs_(ctx.writer<msg::JobEventBatch>(transport::topics::job_events), threaded(ctx),
            window(ctx, transport::topics::job_events)) {}

std::int32_t TracePublisher::fewest_readers() const {
  return std::min({invocations_.matched_count(), windows_.matched_count(), jobs_.matched_count()});
}

bool TracePublisher::connected() const {
  return invocations_.matched_count() > 0 && windows_.matched_count() > 0 &&
         jobs_.matched_count() > 0;
}

std::string TracePublisher::describe() const {
  return "readers matched: invocation_record " + std::to_string(invocations_.matched_count()) +
         ", job_statistics " + std::to_string(windows_.matched_count()) + ", job_events " +
         std::to_string(jobs_.matched_count());
}

void TracePublisher::prime() {
  invocations_.push(wire::invocation_primer(id_));
  windows_.push(wire::window_primer(id_));
  jobs_.push(wire::job_events_primer(id_));
}

bool TracePublisher::primed() {
  return invocations_.acknowledged() && windows_.acknowledged() && jobs_.acknowledged();
}

void TracePublisher::attach(sim::Executor& ex, const config::Scenario& sc,
                            std::function<void(const sim::Invocation&)> on_invocation) {
  ex.on_invocation([this, f = std::move(on_invocation)](const sim::Invocation& inv) {
    invocations_.push(wire::to_msg(id_, inv));
    if (f) f(inv);
  });
  ex.on_window([this, &ex, &sc](std::size_t k, const sim::Window& w) {
    windows_.push(wire::window_msg(id_, k, w, sc, ex.kernel()));
    // The job log's full batches go as the run goes, not in one burst at its end: a Cyclone
    // DDS logger lost batches of a Fast DDS executor's end-of-run burst under loss
    // (docs/multi-host.md). The batches are those of the whole log, cut the same way.
    // (A log taken away by take_job_log() is not this one's: nothing is sent then.)
    const auto& log = ex.kernel().log();
    const std::size_t per = wire::kJobEventsPerBatch;
    if (log.size() > jobs_sent_) send_jobs(log, jobs_sent_ + (log.size() - jobs_sent_) / per * per);
  });
}

void TracePublisher::send_jobs(const std::vector<kernel::JobEvent>& log, std::size_t upto) {
  if (upto <= jobs_sent_) return;
  const std::span<const kernel::JobEvent> part(log.data() + jobs_sent_, upto - jobs_sent_);
  for (auto& b : wire::job_batches(id_, part, wire::kJobEventsPerBatch, batches_sent_)) {
    jobs_.push(std::move(b));
    ++batches_sent_;
  }
  jobs_sent_ = upto;
}

void TracePublisher::finish(const sim::Executor& ex, const config::Scenario& sc,
                            msg::TimeControl& end) {
  const auto& rec = ex.record();
  send_jobs(rec.jobs, rec.jobs.size());
  windows_.push(wire::totals_msg(
      id_, rec, sc, static_cast<double>(ex.kernel().busy()) / static_cast<double>(ex.end())));
  // Every sample is written before the end announces the counts. Their
  // acknowledgment is waited for only briefly: a stuck third-party reader
  // never acknowledges the last samples of a writer, and the logger's
  // `stopped` (awaited after the run end) is the proof that it has them all;
  // until then our writers keep repairing what it lacks. A stop (SIGTERM)
  // ends the wait: the caller sees ctx.stop_requested().
  const auto stopped = [this] { return ctx_.stop_requested(); };
  const auto deadline = std::chrono::steady_clock::now() + kAckWait;
  const auto left = [&] {
    return std::max(transport::Duration(0), std::chrono::ceil<transport::Duration>(
                                                deadline - std::chrono::steady_clock::now()));
  };
  std::string unacked;
  for (auto st : {invocations_.flush(left(), stopped), windows_.flush(left(), stopped),
                  jobs_.flush(left(), stopped)}) {
    if (stopped()) return;
    if (st.code() == transport::Errc::timeout && st.message().rfind("acknowledgments", 0) == 0)
      unacked += (unacked.empty() ? "" : ", ") + st.message();
    else if (!st)
      throw node::NodeError("publishing the run's traces: " + st.message());
  }
  if (!unacked.empty())
    std::fprintf(stderr,
                 "executor %u: not every reader acknowledged the traces within %lld ms (%s); "
                 "the logger's confirmation decides\n",
                 static_cast<unsigned>(id_), static_cast<long long>(kAckWait.count()),
                 unacked.c_str());
  wire::set_counts(end, rec);
}

}  // namespace fbsched::nodes
