// SPDX-License-Identifier: Apache-2.0
#pragma once
// Linear time-invariant plants with exact zero-order-hold discretisation.

#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace fbsched::core {

/// Continuous-time x' = A x + B u, y = C x + D u.
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  [[nodiscard]] Eigen::Index states() const { return A.rows(); }
  [[nodiscard]] Eigen::Index inputs() const { return B.cols(); }
  [[nodiscard]] Eigen::Index outputs() const { return C.rows(); }
};

/// Thrown for an ill-formed model (non-proper transfer function, bad shapes).
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// SISO transfer function num(s)/den(s), coefficients in descending powers of s,
/// as a controllable-canonical state space. Requires deg num <= deg den.
[[nodiscard]] StateSpace from_transfer_function(std::vector<double> num, std::vector<double> den);

/// Checks shapes; throws ModelError.
void validate(const StateSpace& ss);

/// The exact ZOH step over dt: x+ = Phi x + Gamma u.
struct ZohStep {
  Eigen::MatrixXd Phi, Gamma;
};

/// Exact ZOH via the matrix exponential of the augmented matrix
/// [[A, B], [0, 0]] * dt (Eigen's MatrixFunctions). Works for any A.
[[nodiscard]] ZohStep zoh(const StateSpace& ss, double dt);

/// A plant instance: holds its state and the input applied by the last
/// actuation, and advances exactly between events.
///
/// Advancing uses the modal form x = V z when A has distinct eigenvalues and
/// V is well conditioned: each mode then advances by exp(lambda dt), which is
/// exact ZOH and costs O(n) per step with no matrix exponential. Otherwise it
/// falls back to zoh() for each step.
class LtiPlant {
 public:
  explicit LtiPlant(StateSpace ss);

  /// Advances the state by dt >= 0 seconds under the held input.
  void advance(double dt) noexcept;
  /// Holds a new input from now on.
  void set_input(const Eigen::VectorXd& u);
  void set_input(double u) {
    if (u_.size() == 1) {
      u_(0) = u;
      set_input(u_);
    } else {
      set_input(Eigen::VectorXd::Constant(1, u));
    }
  }
  /// Sets the state (physical coordinates).
  void set_state(const Eigen::VectorXd& x);

  /// y = C x + D u.
  [[nodiscard]] Eigen::VectorXd output() const;
  /// First output, the common SISO case.
  [[nodiscard]] double output0() const;
  [[nodiscard]] Eigen::VectorXd state() const;
  [[nodiscard]] bool modal() const noexcept { return modal_; }
  [[nodiscard]] const StateSpace& model() const noexcept { return ss_; }

 private:
  using CVec = Eigen::VectorXcd;
  using CMat = Eigen::MatrixXcd;
  StateSpace ss_;
  Eigen::VectorXd u_;
  bool modal_ = false;
  // Modal form.
  CVec lambda_, z_, bu_;         // bu_ = V^-1 B u
  CMat V_, Vinv_, Vinv_B_, CV_;  // CV_ = C V, so outputs need no basis change
  // Fallback: physical state.
  Eigen::VectorXd x_;
};

}  // namespace fbsched::core
