#pragma once
// Publishes what the logger needs to rebuild an executor's run: one
// InvocationRecord per FS invocation and one JobStatistics per window as they
// happen (from their own threads), then the job log, the totals and the end
// of the run with the counts. Used by the lockstep and real-time executors.

#include "fbsched/component/runtime.hpp"
#include "fbsched/sim/executor.hpp"

namespace fbsched::component {

class TracePublisher {
 public:
  TracePublisher(transport::Participant& p, std::uint32_t executor_id);

  /// Hooks the executor's invocation and window callbacks; `on_invocation`
  /// (optional) is called too, e.g. for status.
  void attach(sim::Executor& ex, const config::Scenario& sc,
              std::function<void(const sim::Invocation&)> on_invocation = {});
  /// All trace writers matched at least one reader.
  [[nodiscard]] bool connected() const;
  /// After ex.finish(): sends the job log and the totals, waits until every
  /// trace sample is out and acknowledged, and fills the counts of `end`.
  /// Throws std::runtime_error if publishing failed.
  void finish(const sim::Executor& ex, const config::Scenario& sc, msg::TimeControl& end);

 private:
  std::uint32_t id_;
  AsyncWriter<msg::InvocationRecord> invocations_;
  AsyncWriter<msg::JobStatistics> windows_;
  AsyncWriter<msg::JobEventBatch> jobs_;
};

}  // namespace fbsched::component
