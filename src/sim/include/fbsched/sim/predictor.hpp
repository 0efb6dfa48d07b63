// SPDX-License-Identifier: Apache-2.0
#pragma once
// The executor's view of a remote plant in real time: the newest state
// sample received, predicted forward to a sampling instant with the loop's
// model. The prediction replays the actuations the executor sent after the
// one the sample says the plant had applied, each from its own virtual time,
// so it is the plant's own trajectory (exact, as long as the actuations
// reach the plant on time), however old the sample.
//
// Holding only the last input over the whole age instead (what the executor
// did before) makes the predicted output depend on that input through
// Gamma(age) ~ 1000 age^2: across a gap of lost samples the controller's gain
// through the prediction grows with the age squared, and past ~12 ms it
// exceeds one and the numbers blow up (pos_x to -2.5e51 m in one grid step).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/lti.hpp"

namespace fbsched::sim {

class StatePredictor {
 public:
  /// Sent actuations remembered per loop: at 3 ms per job about 0.4 s. A
  /// state older than that is predicted from the oldest input remembered
  /// (the run is long degraded by then: its staleness bound is 10 ms).
  static constexpr std::size_t kHistory = 128;

  explicit StatePredictor(const std::vector<config::LoopSpec>& loops);

  /// A state sample: the loop's state x (n values) and output y at virtual
  /// time t [s], with the actuation `applied_seq` (0: none yet) the plant's
  /// input at that time. A state of the wrong size leaves the bare output.
  void on_state(std::size_t loop, double t, const double* x, std::size_t n, double y,
                std::uint64_t applied_seq);
  /// An actuation the executor sent: seq (increasing from 1), effective at t [s].
  void on_actuation(std::size_t loop, std::uint64_t seq, double t, double u);
  /// The loop's output at virtual time t [s]; none before any state arrived.
  /// A sample newer than t gives the sample's own output.
  [[nodiscard]] std::optional<double> predict(std::size_t loop, double t);
  /// Virtual time of the newest state of the loop, if any.
  [[nodiscard]] std::optional<double> state_time(std::size_t loop) const;
  /// A loop whose state samples carry a state of the model's size.
  [[nodiscard]] std::size_t loops() const noexcept { return loops_.size(); }

 private:
  struct Sent {
    std::uint64_t seq = 0;
    double t = 0.0, u = 0.0;
  };
  struct Loop {
    core::LtiPlant model;
    bool have = false;
    double t = 0.0;
    Eigen::VectorXd x;
    std::uint64_t applied = 0;
    double y = 0.0;  // a sample without a full state: its output only
    bool state_ok = false;
    std::vector<Sent> ring;  // kHistory entries, the newest at (head - 1)
    std::size_t head = 0, size = 0;
  };
  std::vector<Loop> loops_;
};

}  // namespace fbsched::sim
