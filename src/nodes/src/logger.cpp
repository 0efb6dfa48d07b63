// SPDX-License-Identifier: Apache-2.0
#include "fbsched/nodes/logger.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "fbsched/report/csv.hpp"
#include "fbsched/report/outputs.hpp"
#include "fbsched/wire/wire.hpp"

namespace fbsched::nodes {
namespace {

// Heartbeats come every 200 ms; a second of silence names the lost component.
constexpr std::int64_t kSilence = 1'000'000'000;
// How often the streamed files are flushed and summary.json is rewritten [ns].
constexpr std::int64_t kCheckpoint = 250'000'000;
// What a summary.json written while the run goes says, if nothing replaces it.
constexpr const char* kRunning =
    "the run had not ended when this was written (still running, or the logger was killed)";

}  // namespace

LoggerNode::LoggerNode(const config::Scenario& sc, bool fs_task, LoggerOptions options)
    : sc_(sc), opt_(std::move(options)), assembler_(sc, fs_task), fs_task_(fs_task) {}

void LoggerNode::event(const std::string& component, const std::string& what,
                       std::optional<double> virtual_time) {
  const double wall = static_cast<double>(clock_->now() - t0_) * 1e-9;
  const std::lock_guard lock(events_mutex_);
  events_.push_back({wall, virtual_time, component, what});
}

void LoggerNode::write_events() {
  if (!events_csv_) return;
  std::vector<Event> events;
  {
    const std::lock_guard lock(events_mutex_);
    events.swap(events_);
  }
  auto& c = *events_csv_;
  for (const auto& e : events) {
    // Microseconds, as before: the wall clock is not more exact than that.
    c.number(std::round(e.wall * 1e6) / 1e6);
    if (e.virtual_time)
      c.number(std::round(*e.virtual_time * 1e6) / 1e6);
    else
      c.missing();
    c.text(e.component).text(e.what).end();
  }
}

void LoggerNode::stream(bool all) {
  if (!files_) return;
  // Until the end is in, the last grid point and the last window wait: the end
  // of a diverged run cuts the grid, and its totals would look like one more window.
  all = all || assembler_.ended();
  // The grid: every loop's point k, with the reference and the error as collect() computes them.
  const std::size_t ready = assembler_.grid_ready();
  const std::size_t until = all ? ready : (ready > 0 ? ready - 1 : 0);
  const std::size_t loops = sc_.loops.size();
  std::vector<double> pos(loops), ref(target_->dimension());
  const sim::Time period = assembler_.grid_period();
  for (; grid_written_ < until; ++grid_written_) {
    const sim::Time t = static_cast<sim::Time>(grid_written_) * period;
    target_->at(kernel::to_seconds(t), ref.data());
    for (std::size_t l = 0; l < loops; ++l) pos[l] = assembler_.grid_value(l, grid_written_);
    const auto r = std::span<const double>(ref).first(loops);
    files_->grid(t, pos, r, sim::tracking_error(pos, r));
  }
  // Invocations, and the period change each applied.
  while (const sim::Invocation* inv = assembler_.invocation(invocations_written_)) {
    files_->invocation(*inv);
    if (inv->applied_at >= 0) files_->period({inv->applied_at, inv->periods});
    ++invocations_written_;
  }
  for (; auto w = assembler_.window(windows_written_); ++windows_written_) {
    if (!all && !assembler_.window(windows_written_ + 1)) break;
    files_->window(*w);
  }
  for (; const auto* b = assembler_.batch(batches_written_); ++batches_written_)
    for (const auto& e : *b) files_->job(e);
  write_events();
}

void LoggerNode::checkpoint(const std::string& reason) {
  if (!files_) return;
  files_->flush();
  if (events_csv_) events_csv_->flush();
  // The summary covers what is on disk: the grid rows written, not those held back.
  sim::RunResult part = assembler_.partial_result(grid_written_);
  report::write_summary(
      opt_.out,
      report::summary_document(part, context_, report::Incomplete{reason, part.summary.reached}));
}

std::string LoggerNode::stop_reason(node::NodeContext& ctx) const {
  std::string why = ctx.error().empty() ? "stopped before the run ended" : ctx.error();
  std::string lost;
  for (const auto& [name, c] : seen_)
    if (c.lost) lost += (lost.empty() ? "" : ", ") + name;
  if (!lost.empty()) why += " (no heartbeat from: " + lost + ")";
  return why;
}

void LoggerNode::configure(node::NodeContext& ctx) {
  clock_ = &ctx.clock();
  t0_ = ctx.now();
  context_.program = opt_.program;
  context_.execution = opt_.execution;
  context_.vendor = ctx.participant().vendor();
  context_.domain = ctx.participant().domain_id();
  context_.started = std::chrono::system_clock::now();
  grid_.emplace(ctx.reader<msg::PlantTrace>(transport::topics::plant_trace));
  invocations_.emplace(ctx.reader<msg::InvocationRecord>(transport::topics::invocation_record));
  windows_.emplace(ctx.reader<msg::JobStatistics>(transport::topics::job_statistics));
  jobs_.emplace(ctx.reader<msg::JobEventBatch>(transport::topics::job_events));
  time_.emplace(ctx.reader<msg::TimeControl>(transport::topics::time_control));
  statuses_.emplace(ctx.reader<msg::ComponentStatus>(transport::topics::component_status));
  heartbeats_.emplace(ctx.reader<msg::Heartbeat>(
      transport::topics::heartbeat, {.on_event = [this](const transport::StatusEvent& e) {
        if (e.kind == transport::EventKind::liveliness_changed)
          event("heartbeat",
                "liveliness changed: " + std::to_string(e.alive_count) + " alive, " +
                    std::to_string(e.not_alive_count) + " not alive",
                std::nullopt);
        else if (e.kind == transport::EventKind::deadline_missed)
          event("heartbeat", "a component missed its heartbeat deadline", std::nullopt);
      }}));
}

void LoggerNode::activate(node::NodeContext& ctx) {
  ctx.status().set(msg::ComponentState::starting, 0.0, "writing to " + opt_.out.string());
  if (opt_.out.empty()) return;
  // The files exist from the start, so a run that dies at once still leaves them, marked.
  std::vector<std::string> loops, controls, tasks;
  for (const auto& l : sc_.loops) loops.push_back(l.name);
  for (const std::size_t i : sc_.control_tasks()) controls.push_back(sc_.tasks[i].name);
  for (const auto& t : sc_.tasks) tasks.push_back(t.name);
  if (fs_task_) tasks.emplace_back("FS");
  files_.emplace(opt_.out, loops, controls, tasks);
  std::vector<double> p0;
  for (const std::size_t i : sc_.control_tasks()) p0.push_back(sc_.tasks[i].period);
  files_->period({0, std::move(p0)});
  events_csv_.emplace(opt_.out / "events.csv");
  events_csv_->text("wall_s").text("virtual_s").text("component").text("event").end();
  target_ = sc_.make_target();
  checkpoint(kRunning);
  last_checkpoint_ = ctx.now();
  checkpoint_every_ = kCheckpoint;
}

node::StepResult LoggerNode::step(node::NodeContext& ctx) {
  // Ready means: every trace reader has matched its writer (docs/deploy.md).
  if (!listening_ && grid_->matched_count() > 0 && invocations_->matched_count() > 0 &&
      windows_->matched_count() > 0 && jobs_->matched_count() > 0 && time_->matched_count() > 0) {
    listening_ = true;
    ctx.status().set(msg::ComponentState::ready, 0.0, "listening");
  }
  const std::uint32_t e = opt_.executor_id;
  std::size_t got = 0;
  {
    std::vector<transport::Sample<msg::PlantTrace>> buf;
    got += grid_->take(buf);
    for (const auto& s : buf)
      if (s.info.valid_data && s.data.executor_id == e && s.data.loop_id < sc_.loops.size() &&
          !wire::is_primer(s.data))
        assembler_.add(wire::from_msg(s.data));
  }
  {
    std::vector<transport::Sample<msg::InvocationRecord>> buf;
    got += invocations_->take(buf);
    for (const auto& s : buf) {
      if (!s.info.valid_data || s.data.executor_id != e || wire::is_primer(s.data)) continue;
      auto v = wire::from_msg(s.data);
      if (v.outcome != sim::Invocation::Outcome::applied)
        event("executor", "fallback at invocation " + std::to_string(v.seq) + " (no valid command)",
              kernel::to_seconds(v.t));
      assembler_.add(std::move(v));
    }
  }
  {
    std::vector<transport::Sample<msg::JobStatistics>> buf;
    got += windows_->take(buf);
    for (const auto& s : buf)
      if (s.info.valid_data && s.data.executor_id == e && !wire::is_primer(s.data))
        assembler_.add(wire::from_msg(s.data));
  }
  {
    std::vector<transport::Sample<msg::JobEventBatch>> buf;
    got += jobs_->take(buf);
    for (const auto& s : buf)
      if (s.info.valid_data && s.data.executor_id == e && !wire::is_primer(s.data))
        assembler_.add(wire::from_msg(s.data));
  }
  {
    std::vector<transport::Sample<msg::TimeControl>> buf;
    got += time_->take(buf);
    for (const auto& s : buf) {
      if (!s.info.valid_data || s.data.executor_id != e ||
          !ctx.same_run(s.data.run_id, "run control"))
        continue;
      if (s.data.kind == msg::TimeControlKind::run_start) {
        started_ = true;
        context_.speed = s.data.speed;
        context_.run_id = s.data.run_id;
        ctx.status().set(msg::ComponentState::running, 0.0);
      } else if (s.data.kind == msg::TimeControlKind::run_end) {
        assembler_.end(wire::run_end(s.data));
        end_seen_ = ctx.now();
      } else if (s.data.kind == msg::TimeControlKind::run_abort) {
        throw node::NodeError("the executor aborted the run: " + s.data.message);
      }
    }
  }
  {
    std::vector<transport::Sample<msg::ComponentStatus>> buf;
    got += statuses_->take(buf);
    for (const auto& s : buf)
      if (s.info.valid_data && s.data.component_id != ctx.id()) {
        // The executor's verdict arrives with its run end; what another
        // component found (e.g. a real-time plant's late actuations) only here.
        if (s.data.state == msg::ComponentState::degraded &&
            s.data.kind != msg::ComponentKind::executor && !degraded_)
          degraded_ = std::pair(s.data.virtual_time, s.data.component_id + ": " + s.data.message);
        event(s.data.component_id,
              std::string(node::to_string(s.data.state)) + (s.data.message.empty() ? "" : ": ") +
                  s.data.message,
              s.data.virtual_time);
      }
  }
  {
    std::vector<transport::Sample<msg::Heartbeat>> buf;
    got += heartbeats_->take(buf);
    const std::int64_t now = ctx.now();
    for (const auto& s : buf) {
      if (!s.info.valid_data || s.data.component_id == ctx.id()) continue;
      auto& c = seen_[s.data.component_id];
      if (c.lost) event(s.data.component_id, "heartbeat is back", s.data.virtual_time);
      c = {now, s.data.virtual_time, false};
    }
    for (auto& [name, c] : seen_)
      if (!c.lost && now - c.last > kSilence) {
        c.lost = true;
        event(name, "lost: no heartbeat for 1 s", c.virtual_time);
      }
  }
  ctx.status().progress(assembler_.progress());
  stream(false);
  if (files_ && ctx.now() - last_checkpoint_ >= checkpoint_every_ &&
      assembler_.progress() != checkpoint_progress_) {
    const std::int64_t start = ctx.now();
    checkpoint(kRunning);
    last_checkpoint_ = ctx.now();
    checkpoint_progress_ = assembler_.progress();
    // The summary is rebuilt from all that is in: a long run checkpoints less often,
    // so that it costs at most about 5 % of the logger's time.
    checkpoint_every_ = std::max(kCheckpoint, 20 * (last_checkpoint_ - start));
  }
  if (assembler_.complete()) return node::StepResult::done();
  if (assembler_.ended() && static_cast<double>(ctx.now() - end_seen_) * 1e-9 > opt_.drain_timeout)
    throw node::NodeError("the run ended but its traces are incomplete after " +
                          std::to_string(opt_.drain_timeout) + " s: " + assembler_.missing());
  if (!started_ && !assembler_.ended() &&
      static_cast<double>(ctx.now() - t0_) * 1e-9 > opt_.start_timeout)
    throw node::NodeError("no run started within " + std::to_string(opt_.start_timeout) + " s");
  return got > 0 ? node::StepResult::busy() : node::StepResult::idle();
}

std::optional<node::Node::Problem> LoggerNode::problem() const {
  if (!result_ || result_->summary.verdict.valid()) return std::nullopt;
  const auto& v = result_->summary.verdict;
  return Problem{v.kind == sim::Verdict::Kind::diverged ? node::NodeOutcome::diverged
                                                        : node::NodeOutcome::degraded,
                 "the run is not valid (" + std::string(sim::to_string(v.kind)) + "): " + v.reason};
}

void LoggerNode::shutdown(node::NodeContext&) {
  // No middleware thread may call back into a node that is going away.
  heartbeats_.reset();
  statuses_.reset();
}

void LoggerNode::deactivate(node::NodeContext& ctx, bool aborted) {
  if (aborted || !assembler_.complete()) {
    // What came in is on disk, marked incomplete with the reason and how far it got.
    std::string written;
    if (files_) {
      stream(true);
      checkpoint(stop_reason(ctx));
      files_->close();
      events_csv_->close();
      files_.reset();
      written = "; wrote what there was to " + opt_.out.string();
    }
    if (ctx.error().empty())
      ctx.status().set(msg::ComponentState::stopped, 0.0, "stopped before the run ended" + written);
    return;
  }
  result_ = assembler_.result();
  if (degraded_)
    result_->summary.verdict.mark(sim::Verdict::Kind::degraded, degraded_->first,
                                  degraded_->second);
  if (files_) {
    // A write that fails (a full disk) fails the logger, naming the file.
    stream(true);
    files_->close();
    files_.reset();
    write_events();
    events_csv_->close();
    report::write_summary(opt_.out, report::summary_document(*result_, context_));
  }
  ctx.status().set(msg::ComponentState::stopped, sc_.duration, "wrote " + opt_.out.string());
}

}  // namespace fbsched::nodes
