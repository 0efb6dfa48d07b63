// SPDX-License-Identifier: Apache-2.0
#pragma once
// The five trace files of a run (trajectory, scheduler, periods, utilisation,
// jobs: docs/outputs.md), written row by row as the run goes. Rows go to the
// kernel in blocks of whole records (CsvWriter), so whatever stops the
// program, each file on disk is valid CSV up to its last whole record: no
// torn last line. write_outputs() writes through the same rows, so a streamed
// run and an in-memory one give the same bytes.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fbsched/report/csv.hpp"
#include "fbsched/sim/simulate.hpp"

namespace fbsched::report {

class TraceFiles {
 public:
  /// Creates `dir` and the five files with their headers. Throws OutputError.
  /// `loops` and `control_tasks` name the columns; `tasks` (kernel order, FS
  /// last if any) names the task of each job event.
  TraceFiles(const std::filesystem::path& dir, const std::vector<std::string>& loops,
             const std::vector<std::string>& control_tasks, std::vector<std::string> tasks);
  /// The same names as a RunResult's.
  TraceFiles(const std::filesystem::path& dir, const sim::RunResult& r)
      : TraceFiles(dir, r.loop_names, r.control_names, r.task_names) {}

  /// One grid point: each loop's output and reference, and the tracking error.
  void grid(sim::Time t, std::span<const double> position, std::span<const double> reference,
            double error);
  void invocation(const sim::Invocation& inv);
  void period(const sim::PeriodChange& p);
  void window(const sim::Window& w);
  void job(const kernel::JobEvent& e);
  /// Hands every whole record written so far to the kernel.
  void flush();
  /// Flushes and closes every file; throws OutputError if anything was lost.
  void close();

 private:
  std::vector<std::string> tasks_;
  CsvWriter trajectory_, scheduler_, periods_, utilisation_, jobs_;
};

/// sim::simulate_streamed()'s rows into the TraceFiles of `dir`, created when
/// the run names its columns.
class TraceFileSink final : public sim::TraceSink {
 public:
  explicit TraceFileSink(std::filesystem::path dir) : dir_(std::move(dir)) {}
  void begin(const sim::RunResult& names) override { files_.emplace(dir_, names); }
  void grid(sim::Time t, std::span<const double> position, std::span<const double> reference,
            double error) override {
    files_->grid(t, position, reference, error);
  }
  void invocation(const sim::Invocation& inv) override { files_->invocation(inv); }
  void period(const sim::PeriodChange& p) override { files_->period(p); }
  void window(const sim::Window& w) override { files_->window(w); }
  void job(const kernel::JobEvent& e) override { files_->job(e); }
  /// Closes the files; throws OutputError if anything was lost.
  void close() {
    if (files_) files_->close();
  }

 private:
  std::filesystem::path dir_;
  std::optional<TraceFiles> files_;
};

}  // namespace fbsched::report
