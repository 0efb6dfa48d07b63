// SPDX-License-Identifier: Apache-2.0
#pragma once
// Plant hosting in lockstep: one PlantSim per executor id, with sample
// requests answered only after every actuation they name has been applied,
// in sequence order. DDS orders no topic against another, so requests and
// actuations may arrive in any interleaving; the answers do not depend on it.
// Pure: no clock, no I/O, no DDS. Start-up probes (wire seq 0) are the
// node's business, not the host's.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sim/plant_sim.hpp"

namespace fbsched::sim {

struct Actuation {
  std::uint32_t executor_id = 0;
  std::uint32_t loop = 0;
  std::uint64_t seq = 0;  ///< per (executor, loop), from 1
  Time t = 0;
  double u = 0.0;
};

/// "Give me loop `loop`'s output at t, after applying actuation `actuation_seq`."
struct SampleRequest {
  std::uint32_t executor_id = 0;
  std::uint32_t loop = 0;
  std::uint64_t seq = 0;  ///< per (executor, loop), from 1
  Time t = 0;
  std::uint64_t actuation_seq = 0;  ///< 0: no actuation sent yet on this loop
  /// The loop's latest actuation riding along (piggybacked), so a control job
  /// costs one exchange: it counts as if it had come on its own, first.
  std::optional<Actuation> carried;
};

struct SampleAnswer {
  std::uint32_t executor_id = 0;
  std::uint32_t loop = 0;
  std::uint64_t request_seq = 0;
  Time t = 0;
  double y = 0.0;
};

/// One block of a loop's grid record, for the trace topic.
struct GridBlock {
  std::uint32_t executor_id = 0;
  std::uint32_t loop = 0;
  std::uint64_t first = 0;  ///< grid index of values[0]
  Time grid_period = 0;
  std::vector<double> values;
};

/// Cuts loop `loop`'s grid record from `published` on into blocks of at most
/// `block` points (full blocks only, or everything left when `all`), and
/// advances `published` past them. PlantHost and the real-time plant share it.
void cut_grid_blocks(const PlantSim& sim, std::uint32_t executor_id, std::size_t loop,
                     std::size_t block, bool all, std::size_t& published,
                     std::vector<GridBlock>& out);

class PlantHost {
 public:
  explicit PlantHost(const config::Scenario& sc);

  /// Both throw std::invalid_argument for a loop outside the scenario (or a
  /// carried actuation for another executor or loop than its request's).
  void on_request(const SampleRequest& r);
  void on_actuation(const Actuation& a);
  /// Appends every request now answerable (its actuations applied), in
  /// order per loop, and removes them.
  void answer(std::vector<SampleAnswer>& out);
  /// The executor's run ended at t (normally: `finished`; else aborted):
  /// applies every actuation received, advances to t if finished.
  void end(std::uint32_t executor_id, Time t, bool finished);
  [[nodiscard]] bool ended(std::uint32_t executor_id) const;
  /// True once at least one executor is known, and every known one ended.
  [[nodiscard]] bool all_ended() const;
  /// Ensures an instance for `executor_id` exists (e.g. on its run start).
  void add(std::uint32_t executor_id);
  /// Appends the grid points not yet handed out, in blocks of at most
  /// `block` points: full blocks only, or everything left when `all` (and
  /// always everything left of an executor that ended: its grid is final).
  void grid_blocks(std::size_t block, bool all, std::vector<GridBlock>& out);
  /// Undo the last grid_blocks() hand-out for `executor_id` back to the given
  /// per-loop counts (a failed write is retried later).
  [[nodiscard]] std::vector<std::size_t> published(std::uint32_t executor_id) const;
  void set_published(std::uint32_t executor_id, std::vector<std::size_t> published);
  [[nodiscard]] std::size_t loops() const noexcept { return loops_; }
  [[nodiscard]] const PlantSim* plant(std::uint32_t executor_id) const;

 private:
  // Per loop, requests and actuations wait in small vectors sorted by seq
  // (nearly always one or two entries, appended at the back): their capacity
  // is reused, so hosting allocates nothing per sample once running.
  struct Instance {
    std::unique_ptr<PlantSim> sim;
    std::vector<std::vector<SampleRequest>> requests;  // per loop, in seq order
    std::vector<std::vector<Actuation>> acts;          // per loop, in seq order
    std::vector<std::uint64_t> applied;                // last actuation applied, per loop
    std::vector<std::uint64_t> answered;               // last request answered, per loop
    std::vector<std::size_t> published;                // grid points handed out, per loop
    bool ended = false;
  };
  Instance& instance(std::uint32_t executor_id);
  bool apply_until(Instance& in, std::size_t loop, std::uint64_t upto);

  const config::Scenario& sc_;
  std::size_t loops_;
  std::map<std::uint32_t, Instance> instances_;
  // The instance last looked up (map nodes do not move): one executor is the common case.
  std::uint32_t last_id_ = 0;
  Instance* last_ = nullptr;
};

}  // namespace fbsched::sim
