// SPDX-License-Identifier: Apache-2.0
#include "fbsched/core/pid.hpp"

#include <gtest/gtest.h>

using fbsched::core::DerivativeOn;
using fbsched::core::Pid;

// Values computed by hand from TrueTime's pidcalc (see pid.hpp).
TEST(Pid, MeasurementDerivativeStepsMatchHandComputation) {
  Pid pid({.K = 2.0,
           .Ti = 0.5,
           .Td = 0.1,
           .beta = 0.5,
           .N = 10.0,
           .derivative = DerivativeOn::measurement});
  // h = 0.01: P = 0.6, a_d = 0.5, b_d = 10, D = -2, u = -1.4, then I = 0.032.
  EXPECT_NEAR(pid.step(1.0, 0.2, 0.01), -1.4, 1e-12);
  EXPECT_NEAR(pid.integral(), 0.032, 1e-12);
  // h = 0.02 (the period changed): P = 0.4, a_d = 1/3, b_d = 20/3, D = -4/3.
  EXPECT_NEAR(pid.step(1.0, 0.3, 0.02), 0.4 + 0.032 - 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(pid.derivative(), -4.0 / 3.0, 1e-12);
  EXPECT_NEAR(pid.integral(), 0.088, 1e-12);
}

TEST(Pid, ErrorDerivativeStepsMatchHandComputation) {
  Pid pid(
      {.K = 1.0, .Ti = 0.0, .Td = 0.05, .beta = 1.0, .N = 5.0, .derivative = DerivativeOn::error});
  // e = 1: P = 1, a_d = 0.5, b_d = 2.5, D = 2.5.
  EXPECT_NEAR(pid.step(1.0, 0.0, 0.01), 3.5, 1e-12);
  // e = 0.5: P = 0.5, D = 1.25 - 1.25 = 0.
  EXPECT_NEAR(pid.step(1.0, 0.5, 0.01), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.0);
}

TEST(Pid, ResetForgetsHistory) {
  Pid pid({.K = 1.0, .Ti = 0.1, .Td = 0.0});
  (void)pid.step(1.0, 0.0, 0.01);
  pid.reset();
  EXPECT_DOUBLE_EQ(pid.integral(), 0.0);
  EXPECT_NEAR(pid.step(1.0, 0.0, 0.01), 1.0, 1e-15);
}
