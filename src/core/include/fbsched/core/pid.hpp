// SPDX-License-Identifier: Apache-2.0
#pragma once
// PID in TrueTime's form (its pidcalc), with the period h taken per call.

namespace fbsched::core {

/// Which signal the derivative acts on.
enum class DerivativeOn { measurement, error };

/// The derivative's memory at the first step.
///  - zero: y_old = e_old = 0, so the first D term reacts to the whole first sample;
///  - bumpless: the first sample initialises y_old / e_old, so the first D term is 0.
enum class PidInitial { zero, bumpless };

/// The h the host passes to step(): the task's assigned (current) period, or
/// the measured interval since the task's previous sample (the assigned period
/// at the first job). Pid itself only sees the h it is given.
enum class PidPeriod { assigned, measured };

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
  /// Initial state of the derivative's memory.
  PidInitial initial = PidInitial::zero;
  /// Which h the host uses (read by the executor, not by Pid).
  PidPeriod h = PidPeriod::assigned;
};

/// One loop's controller state:
///   P = K (beta r - y)
///   D = a_d D + b_d (y_old - y)     [or (e - e_old) when derivative acts on the error]
///   u = P + I + D
///   I = I + K h / Ti (r - y)        (updated after u, as in pidcalc)
/// with a_d = Td / (N h + Td) and b_d = N K Td / (N h + Td), h the period given to step()
/// (the task's assigned period, or the measured sampling interval; see PidPeriod).
/// y_old, e_old start at 0, or at the first sample's values (PidInitial::bumpless).
class Pid {
 public:
  explicit Pid(PidParams p) : p_(p) {}
  /// Computes u for reference r and measurement y, with period h > 0.
  double step(double r, double y, double h) noexcept {
    const double e = r - y;
    if (first_) {
      first_ = false;
      if (p_.initial == PidInitial::bumpless) {
        y_old_ = y;
        e_old_ = e;
      }
    }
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
  void reset() noexcept {
    I_ = D_ = y_old_ = e_old_ = 0.0;
    first_ = true;
  }
  [[nodiscard]] const PidParams& params() const noexcept { return p_; }
  [[nodiscard]] double integral() const noexcept { return I_; }
  [[nodiscard]] double derivative() const noexcept { return D_; }

 private:
  PidParams p_;
  double I_ = 0.0, D_ = 0.0, y_old_ = 0.0, e_old_ = 0.0;
  bool first_ = true;
};

}  // namespace fbsched::core
