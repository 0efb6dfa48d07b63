// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/trace.hpp"

#include <algorithm>
#include <utility>

namespace fbsched::sim {

TraceAssembler::TraceAssembler(const config::Scenario& sc, bool fs_task)
    : sc_(sc),
      fs_(fs_task),
      end_time_(kernel::from_seconds(sc.duration)),
      grid_period_(kernel::from_seconds(sc.sample_period)),
      window_(kernel::from_seconds(sc.window)),
      grid_n_(static_cast<std::size_t>((end_time_ + grid_period_ - 1) / grid_period_)),
      windows_n_(static_cast<std::size_t>((end_time_ + window_ - 1) / window_)),
      grid_(sc.loops.size(), std::vector<double>(grid_n_)),
      grid_have_(sc.loops.size(), std::vector<bool>(grid_n_)),
      grid_got_(sc.loops.size(), 0) {}

void TraceAssembler::add(Invocation inv) {
  const std::uint64_t seq = inv.seq;
  inv_.insert_or_assign(seq, std::move(inv));
}

void TraceAssembler::add(WindowSample w) {
  const std::uint64_t k = w.k;
  windows_.insert_or_assign(k, std::move(w));
}

void TraceAssembler::add(JobBatch b) {
  if (batches_.count(b.seq) != 0) return;
  job_events_ += b.events.size();
  batches_.emplace(b.seq, std::move(b.events));
}

void TraceAssembler::add(const GridBlock& g) {
  if (g.loop >= grid_.size()) return;
  auto& values = grid_[g.loop];
  auto& have = grid_have_[g.loop];
  // Counted once per point: a block sent again must not make the grid look complete.
  for (std::size_t i = 0; i < g.values.size() && g.first + i < grid_n_; ++i) {
    const std::size_t k = g.first + i;
    values[k] = g.values[i];
    if (!have[k]) {
      have[k] = true;
      ++grid_got_[g.loop];
    }
  }
}

void TraceAssembler::end(const RunEnd& e) {
  end_ = e;
  // A diverged run ended early: expect the grid and the windows up to there.
  if (e.verdict.kind == Verdict::Kind::diverged && e.reached > 0 && e.reached < end_time_) {
    end_time_ = e.reached;
    grid_n_ = static_cast<std::size_t>((end_time_ + grid_period_ - 1) / grid_period_);
    windows_n_ = static_cast<std::size_t>(end_time_ / window_);
    for (auto& g : grid_) g.resize(grid_n_);
    for (std::size_t l = 0; l < grid_have_.size(); ++l) {
      grid_have_[l].resize(grid_n_);
      grid_got_[l] =
          static_cast<std::size_t>(std::count(grid_have_[l].begin(), grid_have_[l].end(), true));
    }
  }
}

bool TraceAssembler::complete() const {
  if (!end_) return false;
  for (std::size_t n : grid_got_)
    if (n < grid_n_) return false;
  // windows_n_ windows and the totals (k == windows_n_).
  return inv_.size() >= end_->invocations && job_events_ >= end_->job_events &&
         windows_.size() > windows_n_;
}

std::string TraceAssembler::missing() const {
  std::string m;
  for (std::size_t l = 0; l < grid_got_.size(); ++l)
    m += " grid[" + std::to_string(l) + "] " + std::to_string(grid_got_[l]) + "/" +
         std::to_string(grid_n_);
  const std::uint64_t invocations = end_ ? end_->invocations : 0;
  m += ", invocations " + std::to_string(inv_.size()) + "/" + std::to_string(invocations);
  if (inv_.size() < invocations) {
    std::uint64_t first = 0;
    while (inv_.count(first) != 0) ++first;
    m += " (first missing " + std::to_string(first) + ")";
  }
  const std::uint64_t events = end_ ? end_->job_events : 0;
  m += ", job events " + std::to_string(job_events_) + "/" + std::to_string(events);
  if (job_events_ < events) {
    // Batches are numbered from 0: name the first gap.
    std::uint64_t first = 0;
    while (batches_.count(first) != 0) ++first;
    m += " in " + std::to_string(batches_.size()) + " batches (first missing " +
         std::to_string(first) + ")";
  }
  return m + ", windows " + std::to_string(windows_.size()) + "/" + std::to_string(windows_n_ + 1);
}

double TraceAssembler::progress() const {
  return inv_.empty() ? 0.0 : kernel::to_seconds(inv_.rbegin()->second.t);
}

ExecutorRecord TraceAssembler::record() const {
  ExecutorRecord rec;
  rec.invocations.reserve(inv_.size());
  for (const auto& [seq, v] : inv_) rec.invocations.push_back(v);
  for (const auto& [k, w] : windows_) {
    if (k >= windows_n_) {  // the totals, after the run
      for (const auto& t : w.tasks) rec.totals.push_back({t.released, t.completed, t.missed});
      continue;
    }
    Window win;
    win.t0 = static_cast<Time>(k) * window_;
    win.t1 = std::min(end_time_, win.t0 + window_);
    win.busy_fraction = w.busy_fraction;
    for (const auto& t : w.tasks) win.missed.push_back(t.missed);
    rec.windows.push_back(std::move(win));
  }
  rec.jobs.reserve(job_events_);
  for (const auto& [seq, b] : batches_) rec.jobs.insert(rec.jobs.end(), b.begin(), b.end());
  // Commands refused while waiting (stale, duplicate, invalid) are only in the executor's count.
  if (end_) {
    rec.rejected = end_->rejected;
    rec.foreign = end_->foreign;
    rec.verdict = end_->verdict;
  }
  rec.reached = end_time_;
  return rec;
}

RunResult TraceAssembler::result() const {
  return collect(sc_, fs_, record(), grid_, grid_period_);
}

}  // namespace fbsched::sim
