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
      grid_got_(sc.loops.size(), 0),
      grid_contig_(sc.loops.size(), 0) {}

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
  auto& c = grid_contig_[g.loop];
  while (c < grid_n_ && have[c]) ++c;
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
      grid_contig_[l] = std::min(grid_contig_[l], grid_n_);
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

std::size_t TraceAssembler::grid_ready() const noexcept {
  std::size_t n = grid_n_;
  for (const std::size_t c : grid_contig_) n = std::min(n, c);
  return grid_contig_.empty() ? 0 : n;
}

const Invocation* TraceAssembler::invocation(std::uint64_t seq) const {
  const auto it = inv_.find(seq);
  return it == inv_.end() ? nullptr : &it->second;
}

std::optional<Window> TraceAssembler::window(std::size_t k) const {
  if (k >= windows_n_) return std::nullopt;
  const auto it = windows_.find(k);
  if (it == windows_.end()) return std::nullopt;
  Window win;
  win.t0 = static_cast<Time>(k) * window_;
  win.t1 = std::min(end_time_, win.t0 + window_);
  win.busy_fraction = it->second.busy_fraction;
  for (const auto& t : it->second.tasks) win.missed.push_back(t.missed);
  return win;
}

const std::vector<kernel::JobEvent>* TraceAssembler::batch(std::uint64_t seq) const {
  const auto it = batches_.find(seq);
  return it == batches_.end() ? nullptr : &it->second;
}

RunResult TraceAssembler::partial_result(std::size_t grid_limit) const {
  ExecutorRecord rec;
  for (std::uint64_t s = 0; const Invocation* inv = invocation(s); ++s)
    rec.invocations.push_back(*inv);
  std::size_t k = 0;
  for (; auto w = window(k); ++k) rec.windows.push_back(std::move(*w));
  // The totals after the run, or the counts at the end of the last window in.
  auto totals = windows_.end();
  if (k == windows_n_) totals = windows_.find(windows_n_);
  if (totals == windows_.end() && k > 0) totals = windows_.find(k - 1);
  if (totals != windows_.end())
    for (const auto& t : totals->second.tasks)
      rec.totals.push_back({t.released, t.completed, t.missed});
  for (std::uint64_t s = 0; const auto* b = batch(s); ++s)
    rec.jobs.insert(rec.jobs.end(), b->begin(), b->end());
  if (end_) {
    rec.rejected = end_->rejected;
    rec.foreign = end_->foreign;
    rec.verdict = end_->verdict;
  }
  const std::size_t n = std::min(grid_ready(), grid_limit);
  std::vector<std::vector<double>> grid;
  for (const auto& g : grid_) grid.emplace_back(g.begin(), g.begin() + static_cast<long>(n));
  const Time reached = std::min(static_cast<Time>(n) * grid_period_,
                                rec.windows.empty() ? Time{0} : rec.windows.back().t1);
  rec.reached = reached;
  RunResult r = collect(sc_, fs_, rec, grid, grid_period_);
  r.summary.reached = kernel::to_seconds(std::min(reached, end_time_));
  return r;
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
