// SPDX-License-Identifier: Apache-2.0
#include "fbsched/report/trace_files.hpp"

#include "fbsched/report/file.hpp"

namespace fbsched::report {
namespace {
std::filesystem::path made(const std::filesystem::path& dir, const char* file) {
  create_output_dir(dir);
  return dir / file;
}
}  // namespace

TraceFiles::TraceFiles(const std::filesystem::path& dir, const std::vector<std::string>& loops,
                       const std::vector<std::string>& control_tasks,
                       std::vector<std::string> tasks)
    : tasks_(std::move(tasks)),
      trajectory_(made(dir, "trajectory.csv")),
      scheduler_(dir / "scheduler.csv"),
      periods_(dir / "periods.csv"),
      utilisation_(dir / "utilisation.csv"),
      jobs_(dir / "jobs.csv") {
  trajectory_.text("t");
  for (const auto& l : loops) trajectory_.text("pos_" + l);
  for (const auto& l : loops) trajectory_.text("ref_" + l);
  trajectory_.text("err").end();
  scheduler_.text("seq")
      .text("t")
      .text("u_measured")
      .text("u_actual")
      .text("outcome")
      .text("commanded_by");
  for (const auto& n : control_tasks) scheduler_.text("h_" + n);
  scheduler_.end();
  periods_.text("t");
  for (const auto& n : control_tasks) periods_.text("h_" + n);
  periods_.end();
  utilisation_.text("t0").text("t1").text("u_actual").end();
  jobs_.text("t").text("task").text("job").text("event").end();
}

void TraceFiles::grid(sim::Time t, std::span<const double> position,
                      std::span<const double> reference, double error) {
  trajectory_.number(kernel::to_seconds(t));
  for (const double p : position) trajectory_.number(p);
  for (const double r : reference) trajectory_.number(r);
  trajectory_.number(error).end();
}

void TraceFiles::invocation(const sim::Invocation& inv) {
  scheduler_.integer(inv.seq)
      .number(kernel::to_seconds(inv.t))
      .number(inv.measured_utilisation)
      .number(inv.actual_utilisation)
      .text(sim::to_string(inv.outcome))
      .text(inv.commanded_by);
  for (const double p : inv.periods) scheduler_.number(p);
  scheduler_.end();
}

void TraceFiles::period(const sim::PeriodChange& p) {
  periods_.number(kernel::to_seconds(p.t));
  for (const double v : p.periods) periods_.number(v);
  periods_.end();
}

void TraceFiles::window(const sim::Window& w) {
  utilisation_.number(kernel::to_seconds(w.t0))
      .number(kernel::to_seconds(w.t1))
      .number(w.busy_fraction)
      .end();
}

void TraceFiles::job(const kernel::JobEvent& e) {
  jobs_.number(kernel::to_seconds(e.t))
      .text(tasks_.at(e.task))
      .integer(std::uint64_t{e.job})
      .text(kernel::to_string(e.kind))
      .end();
}

void TraceFiles::flush() {
  for (CsvWriter* c : {&trajectory_, &scheduler_, &periods_, &utilisation_, &jobs_}) c->flush();
}

void TraceFiles::close() {
  for (CsvWriter* c : {&trajectory_, &scheduler_, &periods_, &utilisation_, &jobs_}) c->close();
}

}  // namespace fbsched::report
