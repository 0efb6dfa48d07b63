// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one mapping between the simulation's types and the wire messages
// (fbsched::msg). Every component converts here, so the wire's sequence
// numbering is decided in one place:
//   - reports and commands carry j + kSeqOffset on the wire (j from 0), and
//     kProbeSeq (0) marks a start-up probe, never a real invocation;
//   - invocation records, windows and job batches carry their own index.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/kernel/kernel.hpp"
#include "fbsched/msg/messages.hpp"
#include "fbsched/sched/host.hpp"
#include "fbsched/sim/executor.hpp"
#include "fbsched/sim/plant_host.hpp"
#include "fbsched/sim/ports.hpp"
#include "fbsched/sim/trace.hpp"

namespace fbsched::wire {

/// Wire seq of report/command j is j + kSeqOffset.
inline constexpr std::uint64_t kSeqOffset = 1;
/// The seq of a start-up probe on the report, command, request and actuation topics.
inline constexpr std::uint64_t kProbeSeq = 0;

[[nodiscard]] constexpr std::uint64_t to_wire_seq(std::uint64_t j) noexcept {
  return j + kSeqOffset;
}
/// j of a wire seq; nullopt for a probe.
[[nodiscard]] constexpr std::optional<std::uint64_t> from_wire_seq(std::uint64_t seq) noexcept {
  if (seq < kSeqOffset) return std::nullopt;
  return seq - kSeqOffset;
}

// ---- executor <-> scheduler ----
[[nodiscard]] msg::UtilisationReport to_msg(std::uint32_t executor_id, const sim::Report& r,
                                            std::int64_t now_ns);
[[nodiscard]] msg::TrueExecutionTimes truth_msg(std::uint32_t executor_id, const sim::Report& r);
/// nullopt for a probe.
[[nodiscard]] std::optional<sched::HostReport> from_msg(const msg::UtilisationReport& m);
[[nodiscard]] std::optional<sched::HostTruth> from_msg(const msg::TrueExecutionTimes& m);
/// `scheduler_id`: the sender's component id (PeriodCommand.scheduler_id).
[[nodiscard]] msg::PeriodCommand to_msg(const sched::Decision& d, const std::string& policy,
                                        std::int64_t now_ns, const std::string& scheduler_id);
/// The answer to a probe report: the same periods, probe seq.
[[nodiscard]] msg::PeriodCommand probe_answer(const msg::UtilisationReport& probe,
                                              const std::string& policy, std::int64_t now_ns,
                                              const std::string& scheduler_id);
/// nullopt for a probe answer.
[[nodiscard]] std::optional<sim::Command> from_msg(const msg::PeriodCommand& m);

// ---- executor <-> plant ----
[[nodiscard]] msg::PlantSampleRequest to_msg(const sim::SampleRequest& r);
[[nodiscard]] sim::SampleRequest from_msg(const msg::PlantSampleRequest& m);
[[nodiscard]] msg::ActuatorCommand to_msg(const sim::Actuation& a, std::int64_t now_ns);
[[nodiscard]] sim::Actuation from_msg(const msg::ActuatorCommand& m);
[[nodiscard]] msg::PlantOutput to_msg(const sim::SampleAnswer& a, std::int64_t now_ns);

// ---- traces: executor and plant -> logger ----
[[nodiscard]] msg::InvocationRecord to_msg(std::uint32_t executor_id, const sim::Invocation& inv);
[[nodiscard]] sim::Invocation from_msg(const msg::InvocationRecord& m);
/// Window k with the kernel's cumulative counts.
[[nodiscard]] msg::JobStatistics window_msg(std::uint32_t executor_id, std::uint64_t k,
                                            const sim::Window& w, const config::Scenario& sc,
                                            const kernel::Kernel& kernel);
/// The totals after the run, as window number record.windows.size().
[[nodiscard]] msg::JobStatistics totals_msg(std::uint32_t executor_id,
                                            const sim::ExecutorRecord& rec,
                                            const config::Scenario& sc, double busy_fraction);
[[nodiscard]] sim::WindowSample from_msg(const msg::JobStatistics& m);
/// Job-log entries the executor puts in one JobEventBatch: 32 entries are 1 KB of CDR, so a
/// batch with its RTPS headers fits one 1456-byte datagram (the multi-host configuration's,
/// src/launch/src/network.cpp) and is never RTPS-fragmented. Across hosts, a Fast DDS 2.9 writer
/// whose fragmented batches a Cyclone DDS 0.10 reader partly lost under load reported them all
/// acknowledged while the reader never delivered one (docs/multi-host.md). The IDL's bound,
/// msg::kMaxJobEvents, stays what a reader must accept.
inline constexpr std::size_t kJobEventsPerBatch = 32;
static_assert(kJobEventsPerBatch <= msg::kMaxJobEvents);

/// Job-log entries in batches of `per_batch` (the last one shorter), numbered from
/// `first_seq`: a log sent in parts gets the batches it would get whole.
[[nodiscard]] std::vector<msg::JobEventBatch> job_batches(
    std::uint32_t executor_id, std::span<const kernel::JobEvent> jobs,
    std::size_t per_batch = kJobEventsPerBatch, std::uint64_t first_seq = 0);
[[nodiscard]] sim::JobBatch from_msg(const msg::JobEventBatch& m);
[[nodiscard]] msg::PlantTrace to_msg(const sim::GridBlock& g);
[[nodiscard]] sim::GridBlock from_msg(const msg::PlantTrace& m);

/// Trace primers. Before its first trace sample, each trace writer (the executor's invocation,
/// window and job-event writers, the plant's grid writer) writes one primer and waits until
/// every matched reader acknowledged it. A Cyclone DDS 0.10 reader that is volatile starts a
/// non-Cyclone writer's stream at the last sequence number of the first heartbeat it receives
/// and drops what came before, acknowledging it: under loss or reordering the first samples of
/// a Fast DDS writer vanished while the writer saw them acknowledged (docs/multi-host.md). The
/// primer is what may be dropped. It carries kPrimerSeq as its seq (PlantTrace: as `first`) and
/// no entries; readers skip it (docs/topics.md).
inline constexpr std::uint64_t kPrimerSeq = 0xFFFF'FFFF'FFFF'FFFFULL;
[[nodiscard]] msg::InvocationRecord invocation_primer(std::uint32_t executor_id);
[[nodiscard]] msg::JobStatistics window_primer(std::uint32_t executor_id);
[[nodiscard]] msg::JobEventBatch job_events_primer(std::uint32_t executor_id);
[[nodiscard]] msg::PlantTrace plant_trace_primer(std::uint32_t executor_id);
[[nodiscard]] constexpr bool is_primer(const msg::InvocationRecord& m) noexcept {
  return m.seq == kPrimerSeq;
}
[[nodiscard]] constexpr bool is_primer(const msg::JobStatistics& m) noexcept {
  return m.seq == kPrimerSeq;
}
[[nodiscard]] constexpr bool is_primer(const msg::JobEventBatch& m) noexcept {
  return m.seq == kPrimerSeq;
}
[[nodiscard]] constexpr bool is_primer(const msg::PlantTrace& m) noexcept {
  return m.first == kPrimerSeq;
}

// ---- run control ----
/// Fills the counts a run end carries.
void set_counts(msg::TimeControl& end, const sim::ExecutorRecord& rec);
[[nodiscard]] sim::RunEnd run_end(const msg::TimeControl& m);

}  // namespace fbsched::wire
