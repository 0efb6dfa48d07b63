// SPDX-License-Identifier: Apache-2.0
#pragma once
// A run's output files: what `fbsched simulate`, the logger and the composed
// run write (docs/outputs.md). CSV numbers are a fixed %.10g and the summary's
// layout is fixed, so identical runs give identical bytes; only the summary's
// last member, "provenance" (who ran it, where and when), differs between them.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "fbsched/sim/simulate.hpp"

namespace fbsched::report {

/// summary.json's "schema_version"; data/schemas/summary.schema.json describes it.
inline constexpr int kSummarySchemaVersion = 2;

/// How a run was made. The time model goes into summary.json's "parameters"
/// (equal runs share it); the rest into "provenance".
struct RunContext {
  /// The program that wrote the outputs, e.g. "fbsched simulate" or "fbsched-logger".
  std::string program = "fbsched simulate";
  /// "simulate" (in process), "composed" (the nodes over the in-process
  /// transport) or "distributed" (the nodes as processes over DDS).
  std::string execution = "simulate";
  /// The writer's transport vendor ("fastdds", "cyclonedds", "inproc"); empty for none.
  std::string vendor;
  /// The writer's DDS domain, if it has one.
  std::optional<std::uint32_t> domain;
  /// The run's id (distributed runs), empty if none.
  std::string run_id;
  /// Virtual seconds per wall second of a real-time run; 0 in virtual time
  /// (simulate, composed and lockstep runs).
  double speed = 0.0;
  /// When the run started.
  std::chrono::system_clock::time_point started = std::chrono::system_clock::now();
};

/// Writes trajectory.csv, scheduler.csv, periods.csv, utilisation.csv,
/// jobs.csv and summary.json into dir (created if needed). Every write is
/// checked: throws OutputError (fbsched/report/file.hpp) naming the file.
void write_outputs(const sim::RunResult& r, const std::filesystem::path& dir,
                   const RunContext& context = {});

/// What summary.json says of a run that did not end: `"complete": false` and
/// `"incomplete": {"reason", "reached"}`.
struct Incomplete {
  /// Why the outputs stop where they do, e.g. "stopped before the run ended".
  std::string reason;
  /// The virtual time up to which the traces are on disk [s].
  double reached = 0.0;
};

/// The whole summary.json of a run; `incomplete` for the part of a run that did not end.
[[nodiscard]] std::string summary_document(const sim::RunResult& r, const RunContext& context,
                                           const std::optional<Incomplete>& incomplete = {});
/// Replaces `dir`/summary.json with `text` at once (written beside it, then
/// renamed), so that a reader, or what is left after a crash, sees the old
/// summary or the new one, never half of one. Throws OutputError.
void write_summary(const std::filesystem::path& dir, std::string_view text);
/// The results alone (scenario, policy, noise, seed, duration, diverged, error,
/// utilisation, tasks, scheduler) as a JSON object: a pure function of `s`.
[[nodiscard]] std::string summary_json(const sim::Summary& s);
/// What the equality checks compare of a summary.json: everything before its
/// last member, "provenance" (the same as `sed '/^  "provenance": /,$d'`).
/// The whole text if it has none.
[[nodiscard]] std::string_view comparable_summary(std::string_view summary_json_text);

/// The SHA-256 of a file's bytes in hex; empty if it cannot be read.
[[nodiscard]] std::string file_sha256(const std::filesystem::path& file);

}  // namespace fbsched::report
