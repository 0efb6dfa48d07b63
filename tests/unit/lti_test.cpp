// SPDX-License-Identifier: Apache-2.0
#include "fbsched/core/lti.hpp"

#include <gtest/gtest.h>

#include <cmath>

using fbsched::core::LtiPlant;
using fbsched::core::StateSpace;

namespace {

// p'' = -2 p' + 2000 u from (p0, v0) under constant u, the paper's plant.
struct Analytic {
  double p, v;
};
Analytic analytic(double p0, double v0, double u, double t) {
  const double e = std::exp(-2.0 * t);
  const double one_minus = -std::expm1(-2.0 * t);
  return {p0 + v0 * one_minus / 2.0 + 1000.0 * u * (t - one_minus / 2.0),
          v0 * e + 1000.0 * u * one_minus};
}

StateSpace paper_plant() {
  return fbsched::core::from_transfer_function({1000.0}, {0.5, 1.0, 0.0});
}

double rel(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

}  // namespace

TEST(Lti, TransferFunctionGivesControllableCanonicalForm) {
  const StateSpace ss = paper_plant();
  ASSERT_EQ(ss.states(), 2);
  EXPECT_DOUBLE_EQ(ss.A(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(ss.A(1, 1), -2.0);
  EXPECT_DOUBLE_EQ(ss.A(1, 0), 0.0);
  EXPECT_DOUBLE_EQ(ss.C(0, 0), 2000.0);
  EXPECT_DOUBLE_EQ(ss.D(0, 0), 0.0);
}

TEST(Lti, ImproperTransferFunctionIsRejected) {
  EXPECT_THROW((void)fbsched::core::from_transfer_function({1, 0, 0}, {1, 1}),
               fbsched::core::ModelError);
  EXPECT_THROW((void)fbsched::core::from_transfer_function({1}, {0, 0}), fbsched::core::ModelError);
}

// The plant starts from rest with u = 1, then runs on from a non-zero state
// with another input: both steps must match the closed form.
TEST(Lti, ModalZohMatchesAnalyticSolutionFrom1usTo10ms) {
  for (double dt : {1e-6, 3e-6, 1e-5, 1e-4, 1e-3, 3e-3, 1e-2}) {
    LtiPlant plant(paper_plant());
    ASSERT_TRUE(plant.modal());
    plant.set_input(1.0);
    plant.advance(dt);
    const Analytic a = analytic(0, 0, 1.0, dt);
    // Position is C x = 2000 x1, velocity 2000 x2.
    EXPECT_LT(rel(plant.output0(), a.p), 1e-9) << "dt=" << dt;
    EXPECT_LT(rel(2000.0 * plant.state()(1), a.v), 1e-9) << "dt=" << dt;
    plant.set_input(-0.3);
    plant.advance(dt);
    const Analytic b = analytic(a.p, a.v, -0.3, dt);
    EXPECT_LT(rel(plant.output0(), b.p), 1e-9) << "dt=" << dt;
  }
}

TEST(Lti, MatrixExponentialZohMatchesAnalyticSolution) {
  const StateSpace ss = paper_plant();
  for (double dt : {1e-6, 1e-5, 1e-4, 1e-3, 1e-2}) {
    const auto step = fbsched::core::zoh(ss, dt);
    Eigen::Vector2d x(0.5 / 2000.0, 10.0 / 2000.0);  // p = 0.5, v = 10
    const Eigen::Vector2d next = step.Phi * x + step.Gamma * 2.0;
    const Analytic a = analytic(0.5, 10.0, 2.0, dt);
    EXPECT_LT(rel(2000.0 * next(0), a.p), 1e-9) << "dt=" << dt;
    EXPECT_LT(rel(2000.0 * next(1), a.v), 1e-9) << "dt=" << dt;
  }
}

// 1/s^2 has a defective A: the plant falls back to the matrix exponential.
TEST(Lti, DoubleIntegratorUsesExactFallback) {
  LtiPlant plant(fbsched::core::from_transfer_function({1.0}, {1.0, 0.0, 0.0}));
  EXPECT_FALSE(plant.modal());
  plant.set_input(2.0);
  plant.advance(0.5);
  EXPECT_NEAR(plant.output0(), 0.5 * 2.0 * 0.25, 1e-12);
}

TEST(Lti, AdvancingInPiecesEqualsOneStep) {
  LtiPlant a(paper_plant()), b(paper_plant());
  a.set_input(1.0);
  b.set_input(1.0);
  a.advance(0.004);
  for (int i = 0; i < 4; ++i) b.advance(0.001);
  EXPECT_LT(rel(a.output0(), b.output0()), 1e-12);
}
