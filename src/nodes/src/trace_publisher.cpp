// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/trace_publisher.hpp"

#include "fbsched/wire/wire.hpp"

namespace fbsched::nodes {
namespace {
// In process a write is a copy into the reader's queue: no thread needed.
bool threaded(node::NodeContext& ctx) {
  return ctx.participant().vendor() != "inproc";
}
}  // namespace

TracePublisher::TracePublisher(node::NodeContext& ctx, std::uint32_t executor_id)
    : id_(executor_id),
      invocations_(ctx.writer<msg::InvocationRecord>(transport::topics::invocation_record),
                   threaded(ctx)),
      windows_(ctx.writer<msg::JobStatistics>(transport::topics::job_statistics), threaded(ctx)),
      jobs_(ctx.writer<msg::JobEventBatch>(transport::topics::job_events), threaded(ctx)) {}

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

void TracePublisher::attach(sim::Executor& ex, const config::Scenario& sc,
                            std::function<void(const sim::Invocation&)> on_invocation) {
  ex.on_invocation([this, f = std::move(on_invocation)](const sim::Invocation& inv) {
    invocations_.push(wire::to_msg(id_, inv));
    if (f) f(inv);
  });
  ex.on_window([this, &ex, &sc](std::size_t k, const sim::Window& w) {
    windows_.push(wire::window_msg(id_, k, w, sc, ex.kernel()));
  });
}

void TracePublisher::finish(const sim::Executor& ex, const config::Scenario& sc,
                            msg::TimeControl& end) {
  const auto& rec = ex.record();
  for (auto& b : wire::job_batches(id_, rec.jobs)) jobs_.push(std::move(b));
  windows_.push(wire::totals_msg(
      id_, rec, sc, static_cast<double>(ex.kernel().busy()) / static_cast<double>(ex.end())));
  // Everything the logger counts must be out before the end announces the counts.
  for (const auto& st :
       {invocations_.flush(std::chrono::seconds(10)), windows_.flush(std::chrono::seconds(10)),
        jobs_.flush(std::chrono::seconds(10))})
    if (!st) throw node::NodeError("publishing the run's traces: " + st.message());
  wire::set_counts(end, rec);
}

}  // namespace fbsched::nodes
