// SPDX-License-Identifier: Apache-2.0
// Issue 13: the executor's forward prediction of a remote plant's state
// across lost or late state samples (sim::StatePredictor) is the plant's own
// trajectory, however many samples are lost; holding the last input over the
// sample's age instead blows the closed loop up.
#include "fbsched/sim/predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "fbsched/config/scenario.hpp"
#include "fbsched/core/pid.hpp"
#include "fbsched/sim/plant_sim.hpp"

using fbsched::sim::StatePredictor;

namespace {

fbsched::config::Scenario paper() {
  return fbsched::config::load_scenario(std::filesystem::path(FBSCHED_SOURCE_DIR) /
                                        "deploy/scenarios/paper.yaml");
}

constexpr std::int64_t kUs = 1000;  // ns

struct Outcome {
  double worst_prediction_error = 0.0;  // |predicted - true output| at the jobs [m]
  double worst_output = 0.0;            // |true output| over the run [m]
};

// Loop x of the paper under its PID at h = 3 ms: each job samples at k * 3 ms
// (through `predict`) and actuates 1.2 ms later. The plant publishes its state
// every 1 ms; `delivered(tick)` says which of those samples arrive.
struct Delivered {
  double t = 0.0;
  std::vector<double> x;
};

Outcome closed_loop(
    const std::function<bool(std::int64_t)>& delivered,
    const std::function<double(const Delivered&, StatePredictor&, double, double)>& predict) {
  const auto sc = paper();
  const fbsched::config::LoopSpec& loop = sc.loops[0];
  fbsched::sim::PlantSim plant({loop}, 4'000 * kUs, 2'000'000 * kUs);
  StatePredictor pred({loop});
  fbsched::core::Pid pid(sc.tasks[sc.control_tasks()[0]].pid);
  std::uint64_t seq = 0, applied = 0;
  double u_next = 0.0, u_last = 0.0;
  std::int64_t act_at = -1;
  Outcome o;
  Delivered last;
  for (std::int64_t t = 0; t < 1'000'000 * kUs; t += 100 * kUs) {
    const double ts = static_cast<double>(t) * 1e-9;
    if (t == act_at) {  // the job's completion: the plant has it on time
      plant.actuate(0, t, u_next);
      pred.on_actuation(0, ++seq, ts, u_next);
      applied = seq;
      u_last = u_next;
    }
    if (t % (1'000 * kUs) == 0) {
      const double y = plant.sample(0, t);
      o.worst_output = std::max(o.worst_output, std::abs(y));
      if (delivered(t / (1'000 * kUs))) {
        last = {ts, plant.state(0)};
        pred.on_state(0, ts, last.x.data(), last.x.size(), y, applied);
      }
    }
    if (t % (3'000 * kUs) == 0) {
      const double truth = plant.sample(0, t);
      const double y = pred.state_time(0) ? predict(last, pred, ts, u_last) : truth;
      o.worst_prediction_error = std::max(o.worst_prediction_error, std::abs(y - truth));
      if (!std::isfinite(y) || std::abs(y) > 1e6) {
        o.worst_output = std::numeric_limits<double>::infinity();
        return o;
      }
      u_next = pid.step(0.2 * ts, y, 0.003);  // a ramp reference, 0.2 m/s
      act_at = t + 1'200 * kUs;
    }
  }
  return o;
}

double exact(const Delivered&, StatePredictor& p, double t, double) {
  return *p.predict(0, t);
}

// Every 50th state sample arrives (98 % loss), and none from 0.35 s to 0.55 s.
bool sparse(std::int64_t tick) {
  return tick % 50 == 0 && (tick < 400 || tick > 520);
}

}  // namespace

TEST(Predictor, IsThePlantsTrajectoryAcrossLostSamples) {
  const auto all = closed_loop([](std::int64_t) { return true; }, exact);
  const auto lossy = closed_loop(sparse, exact);
  EXPECT_LT(all.worst_prediction_error, 1e-12);
  // Up to 0.2 s (67 actuations) replayed: exact to rounding.
  EXPECT_LT(lossy.worst_prediction_error, 1e-9);
  EXPECT_LT(lossy.worst_output, 0.25);  // the ramp reaches 0.2 m at 1 s
}

// The prediction the executor made before: the newest state, advanced over
// its age under the last input only. Across the same gaps the loop's gain
// through the prediction grows with the age squared, and the numbers blow up.
TEST(Predictor, HoldingOnlyTheLastInputBlowsUp) {
  const auto sc = paper();
  fbsched::core::LtiPlant m(sc.loops[0].plant);
  const auto held = [&](const Delivered& d, StatePredictor&, double t, double u_last) {
    m.set_state(Eigen::Map<const Eigen::VectorXd>(d.x.data(), 2));
    m.set_input(u_last);
    m.advance(t - d.t);
    return m.output0();
  };
  // With every sample it tracks (the age is below 1 ms) ...
  EXPECT_LT(closed_loop([](std::int64_t) { return true; }, held).worst_output, 0.25);
  // ... and across the gaps it does not.
  EXPECT_FALSE(closed_loop(sparse, held).worst_output < 1e3);
}

TEST(Predictor, NothingBeforeTheFirstState) {
  StatePredictor p(paper().loops);
  EXPECT_FALSE(p.predict(0, 0.01).has_value());
  EXPECT_FALSE(p.state_time(1).has_value());
}

// A state sample taken before the plant applied the last actuation (it
// arrived late): the prediction applies it from the sample's time on.
TEST(Predictor, AnActuationNotYetAppliedActsFromTheSamplesTime) {
  const auto sc = paper();
  fbsched::sim::PlantSim truth({sc.loops[0]}, 4'000 * kUs, 1'000'000 * kUs);
  StatePredictor p({sc.loops[0]});
  truth.actuate(0, 0, 1e-3);
  p.on_actuation(0, 1, 0.0, 1e-3);
  p.on_actuation(0, 2, 0.010, -2e-3);  // due at 10 ms, applied by the plant at 12 ms
  const double y12 = truth.sample(0, 12'000 * kUs);
  auto x = truth.state(0);
  p.on_state(0, 0.012, x.data(), x.size(), y12, 1);  // the plant had only seq 1
  truth.actuate(0, 12'000 * kUs, -2e-3);
  EXPECT_NEAR(*p.predict(0, 0.020), truth.sample(0, 20'000 * kUs), 1e-12);
  // A sample newer than the instant asked for gives its own output.
  EXPECT_NEAR(*p.predict(0, 0.011), y12, 1e-15);
}

// A sample without a state of the model's size: its bare output.
TEST(Predictor, ASampleWithoutAStateGivesItsOutput) {
  StatePredictor p(paper().loops);
  p.on_state(0, 0.5, nullptr, 0, 0.25, 0);
  EXPECT_DOUBLE_EQ(*p.predict(0, 0.6), 0.25);
}
