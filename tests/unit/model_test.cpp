// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fbsched/core/exec_time.hpp"
#include "fbsched/core/rng.hpp"
#include "fbsched/core/trajectory.hpp"

using namespace fbsched::core;

TEST(Trajectory, PaperHalfCircleRunsFromOriginToTwoZeroInFourSeconds) {
  const auto arc = make_arc({});
  const auto p0 = arc->at(0.0), p2 = arc->at(2.0), p4 = arc->at(4.0), p9 = arc->at(9.0);
  EXPECT_NEAR(p0[0], 0.0, 1e-15);
  EXPECT_NEAR(p0[1], 0.0, 1e-15);
  EXPECT_NEAR(p2[0], 1.0, 1e-15);
  EXPECT_NEAR(p2[1], 1.0, 1e-15);
  EXPECT_NEAR(p4[0], 2.0, 1e-15);
  EXPECT_NEAR(p4[1], 0.0, 1e-15);
  EXPECT_EQ(p9, p4);  // held after the end
  // Constant angular speed: a quarter of the arc after 1 s.
  const auto p1 = arc->at(1.0);
  EXPECT_NEAR(p1[0], 1.0 - std::cos(std::numbers::pi / 4), 1e-15);
  EXPECT_NEAR(p1[1], std::sin(std::numbers::pi / 4), 1e-15);
}

TEST(Trajectory, WaypointsInterpolateLinearlyAndHold) {
  const auto w = make_waypoints({{0.0, {0.0, 1.0}}, {2.0, {4.0, 1.0}}, {3.0, {4.0, -1.0}}});
  EXPECT_EQ(w->at(-1.0), (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(w->at(1.0), (std::vector<double>{2.0, 1.0}));
  EXPECT_EQ(w->at(2.5), (std::vector<double>{4.0, 0.0}));
  EXPECT_EQ(w->at(7.0), (std::vector<double>{4.0, -1.0}));
  EXPECT_THROW((void)make_waypoints({{1.0, {0.0}}, {1.0, {1.0}}}), std::invalid_argument);
}

TEST(Trajectory, SinesFollowTheirFormula) {
  const auto s = make_sines({{1.0, 2.0, 0.25, 0.0}});
  EXPECT_NEAR(s->at(1.0)[0], 3.0, 1e-15);
}

TEST(ExecTime, PiecewiseAveragesFollowTable3) {
  ExecProfile p{{{0, 0.0006}, {1, 0.0012}}, 0.0};
  EXPECT_DOUBLE_EQ(p.mean_at(0.5), 0.0006);
  EXPECT_DOUBLE_EQ(p.mean_at(1.0), 0.0012);
  EXPECT_DOUBLE_EQ(p.mean_at(3.9), 0.0012);
  ExecTimeModel m(p, 1, 1);
  EXPECT_DOUBLE_EQ(m.draw(0.2), 0.0006);  // no noise: exactly the average
}

TEST(ExecTime, NoiseHasTheConfiguredVarianceAndIsReproducible) {
  ExecProfile p{{{0, 0.001}}, 0.01};
  ExecTimeModel a(p, 7, 3), b(p, 7, 3), c(p, 8, 3);
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  bool differs = false;
  for (int i = 0; i < n; ++i) {
    const double x = a.draw(0.0);
    EXPECT_EQ(x, b.draw(0.0));
    differs = differs || x != c.draw(0.0);
    const double eps = x / 0.001 - 1.0;
    sum += eps;
    sum2 += eps * eps;
  }
  EXPECT_TRUE(differs);
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.001);   // 4.5 sigma of the sample mean
  EXPECT_NEAR(var, 0.01, 0.0002);  // sd of the sample variance is ~3e-5
}

TEST(Rng, StreamsAreIndependentAndUniformIsInOpenInterval) {
  Rng a(1, 0), b(1, 1);
  EXPECT_NE(a.uniform(), b.uniform());
  Rng u(3, 0);
  for (int i = 0; i < 10000; ++i) {
    const double x = u.uniform();
    ASSERT_GT(x, 0.0);
    ASSERT_LT(x, 1.0);
  }
}
