// SPDX-License-Identifier: Apache-2.0
#pragma once
// PID in TrueTime's form (its pidcalc), with the period h taken per call.

namespace fbsched::core {

/// Which signal the derivative acts on.
enum class DerivativeOn { measurement, error };

struct PidParams {
  /// Proportional gain K.
  double K = 1.0;
  /// Integral time Ti [s]; 0 disables the integral term.
  double Ti = 0.0;
  /// Derivative time Td [s]; 0 disables the derivative term.
  double Td = 0.0;
  /// Set-point weight beta in P = K (beta r - y).
  double beta = 1.0;
  /// Derivative filter N.
  double N = 10.0;
  /// TrueTime's pidcalc differentiates -y; Error differentiates r - y.
  DerivativeOn derivative = DerivativeOn::measurement;
};

/// One loop's controller state:
///   P = K (beta r - y)
///   D = a_d D + b_d (y_old - y)     [or (e - e_old) when derivative acts on the error]
///   u = P + I + D
///   I = I + K h / Ti (r - y)        (updated after u, as in pidcalc)
/// with a_d = Td / (N h + Td) and b_d = N K Td / (N h + Td), h the task's current period.
class Pid {
 public:
  explicit Pid(PidParams p) : p_(p) {}
  /// Computes u for reference r and measurement y, with period h > 0.
  double step(double r, double y, double h) noexcept {
    const double e = r - y;
    const double P = p_.K * (p_.beta * r - y);
    if (p_.Td > 0.0) {
      const double den = p_.N * h + p_.Td;
      const double ad = p_.Td / den;
      const double bd = p_.N * p_.K * p_.Td / den;
      const double diff = p_.derivative == DerivativeOn::error ? e - e_old_ : y_old_ - y;
      D_ = ad * D_ + bd * diff;
    }
    const double u = P + I_ + D_;
    if (p_.Ti > 0.0) I_ += p_.K * h / p_.Ti * e;
    y_old_ = y;
    e_old_ = e;
    return u;
  }
  void reset() noexcept { I_ = D_ = y_old_ = e_old_ = 0.0; }
  [[nodiscard]] const PidParams& params() const noexcept { return p_; }
  [[nodiscard]] double integral() const noexcept { return I_; }
  [[nodiscard]] double derivative() const noexcept { return D_; }

 private:
  PidParams p_;
  double I_ = 0.0, D_ = 0.0, y_old_ = 0.0, e_old_ = 0.0;
};

}  // namespace fbsched::core
