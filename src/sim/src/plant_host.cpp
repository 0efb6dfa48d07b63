// SPDX-License-Identifier: Apache-2.0
#include "fbsched/sim/plant_host.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

namespace fbsched::sim {

PlantHost::PlantHost(const config::Scenario& sc) : sc_(sc), loops_(sc.loops.size()) {}

PlantHost::Instance& PlantHost::instance(std::uint32_t executor_id) {
  if (last_ != nullptr && last_id_ == executor_id) return *last_;
  auto& in = instances_[executor_id];
  last_id_ = executor_id;
  last_ = &in;
  if (!in.sim) {
    in.sim = std::make_unique<PlantSim>(sc_);
    in.requests.resize(loops_);
    in.acts.resize(loops_);
    in.applied.assign(loops_, 0);
    in.published.assign(loops_, 0);
    in.answered.assign(loops_, 0);
  }
  return in;
}

void PlantHost::add(std::uint32_t executor_id) {
  (void)instance(executor_id);  // creates it; the reference is not needed here
}

void PlantHost::on_request(const SampleRequest& r) {
  if (r.loop >= loops_)
    throw std::invalid_argument("plant: sample request for loop " + std::to_string(r.loop) +
                                " of " + std::to_string(loops_));
  if (r.carried) {
    if (r.carried->executor_id != r.executor_id || r.carried->loop != r.loop)
      throw std::invalid_argument("plant: a sample request carries an actuation of another loop");
    on_actuation(*r.carried);
  }
  auto& in = instance(r.executor_id);
  if (r.seq <= in.answered[r.loop]) return;  // answered already: a duplicate
  auto& q = in.requests[r.loop];
  // Requests nearly always come in order, so the search starts at the back.
  auto at = std::find_if(q.rbegin(), q.rend(), [&](const SampleRequest& x) {
              return x.seq <= r.seq;
            }).base();
  if (at != q.begin() && std::prev(at)->seq == r.seq) return;  // queued already
  q.insert(at, r);
}

void PlantHost::on_actuation(const Actuation& a) {
  if (a.loop >= loops_)
    throw std::invalid_argument("plant: actuation for loop " + std::to_string(a.loop) + " of " +
                                std::to_string(loops_));
  auto& in = instance(a.executor_id);
  if (a.seq <= in.applied[a.loop]) return;  // applied already: a duplicate
  auto& q = in.acts[a.loop];
  auto at =
      std::find_if(q.rbegin(), q.rend(), [&](const Actuation& x) { return x.seq <= a.seq; }).base();
  if (at != q.begin() && std::prev(at)->seq == a.seq) return;  // queued already (the first counts)
  q.insert(at, a);
}

bool PlantHost::apply_until(Instance& in, std::size_t loop, std::uint64_t upto) {
  auto& pending = in.acts[loop];
  std::size_t used = 0;
  bool complete = true;
  while (in.applied[loop] < upto) {
    if (used == pending.size() || pending[used].seq != in.applied[loop] + 1) {
      complete = false;
      break;
    }
    in.sim->actuate(loop, pending[used].t, pending[used].u);
    in.applied[loop] = pending[used].seq;
    ++used;
  }
  pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(used));
  return complete;
}

void PlantHost::answer(std::vector<SampleAnswer>& out) {
  for (auto& [e, in] : instances_)
    for (std::size_t l = 0; l < loops_; ++l) {
      auto& q = in.requests[l];
      // The plant only moves forward: a request waits for every earlier one.
      std::size_t done = 0;
      while (done < q.size() && q[done].seq == in.answered[l] + 1 &&
             apply_until(in, l, q[done].actuation_seq)) {
        const SampleRequest& r = q[done];
        out.push_back({e, r.loop, r.seq, r.t, in.sim->sample(l, r.t)});
        in.answered[l] = r.seq;
        ++done;
      }
      q.erase(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(done));
    }
}

void PlantHost::end(std::uint32_t executor_id, Time t, bool finished) {
  auto& in = instance(executor_id);
  // The executor sent every actuation before its end, so all of them count.
  for (std::size_t l = 0; l < loops_; ++l) {
    const auto last = in.acts[l].empty() ? in.applied[l] : in.acts[l].back().seq;
    (void)apply_until(in, l, last);  // false at a gap: what follows a lost actuation stays out
  }
  if (finished) in.sim->finish(t);
  in.ended = true;
}

bool PlantHost::ended(std::uint32_t executor_id) const {
  const auto it = instances_.find(executor_id);
  return it != instances_.end() && it->second.ended;
}

bool PlantHost::all_ended() const {
  return !instances_.empty() && std::all_of(instances_.begin(), instances_.end(),
                                            [](const auto& kv) { return kv.second.ended; });
}

void cut_grid_blocks(const PlantSim& sim, std::uint32_t executor_id, std::size_t loop,
                     std::size_t block, bool all, std::size_t& published,
                     std::vector<GridBlock>& out) {
  if (block == 0) throw std::invalid_argument("plant: grid blocks of 0 points");
  const auto& rec = sim.recorded(loop);
  while (published < rec.size() && (all || rec.size() - published >= block)) {
    const std::size_t n = std::min(block, rec.size() - published);
    out.push_back({executor_id, static_cast<std::uint32_t>(loop), published, sim.grid_period(),
                   std::vector<double>(rec.begin() + static_cast<std::ptrdiff_t>(published),
                                       rec.begin() + static_cast<std::ptrdiff_t>(published + n))});
    published += n;
  }
}

void PlantHost::grid_blocks(std::size_t block, bool all, std::vector<GridBlock>& out) {
  if (block == 0) throw std::invalid_argument("plant: grid blocks of 0 points");
  for (auto& [e, in] : instances_)
    for (std::size_t l = 0; l < loops_; ++l) {
      const bool everything = all || in.ended;
      // Called after every answer: most calls have no full block yet.
      if (!everything && in.sim->recorded(l).size() - in.published[l] < block) continue;
      cut_grid_blocks(*in.sim, e, l, block, everything, in.published[l], out);
    }
}

std::vector<std::size_t> PlantHost::published(std::uint32_t executor_id) const {
  const auto it = instances_.find(executor_id);
  return it == instances_.end() ? std::vector<std::size_t>(loops_, 0) : it->second.published;
}

void PlantHost::set_published(std::uint32_t executor_id, std::vector<std::size_t> published) {
  if (published.size() != loops_)
    throw std::invalid_argument("plant: published counts for " + std::to_string(published.size()) +
                                " loops, not " + std::to_string(loops_));
  instance(executor_id).published = std::move(published);
}

const PlantSim* PlantHost::plant(std::uint32_t executor_id) const {
  const auto it = instances_.find(executor_id);
  return it == instances_.end() ? nullptr : it->second.sim.get();
}

}  // namespace fbsched::sim
