// SPDX-License-Identifier: Apache-2.0
#include "fbsched/core/lti.hpp"

#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace fbsched::core {

StateSpace from_transfer_function(std::vector<double> num, std::vector<double> den) {
  while (!den.empty() && den.front() == 0.0) den.erase(den.begin());
  while (num.size() > 1 && num.front() == 0.0) num.erase(num.begin());
  if (den.size() < 2) throw ModelError("transfer function denominator must have degree >= 1");
  if (num.empty()) throw ModelError("transfer function numerator is empty");
  if (num.size() > den.size())
    throw ModelError("transfer function is improper (deg num > deg den)");
  for (double c : num)
    if (!std::isfinite(c)) throw ModelError("transfer function numerator has a non-finite entry");
  for (double c : den)
    if (!std::isfinite(c)) throw ModelError("transfer function denominator has a non-finite entry");

  const auto n = static_cast<Eigen::Index>(den.size() - 1);
  const double a0 = den.front();
  std::vector<double> a(den.size()), b(den.size(), 0.0);
  for (std::size_t i = 0; i < den.size(); ++i) a[i] = den[i] / a0;
  // Right-align num to the length of den.
  for (std::size_t i = 0; i < num.size(); ++i) b[den.size() - num.size() + i] = num[i] / a0;

  // Controllable canonical form, states x1 = q, x2 = q', ...; y = sum c_k q^(k).
  StateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) ss.A(i, i + 1) = 1.0;
  for (Eigen::Index j = 0; j < n; ++j) ss.A(n - 1, j) = -a[static_cast<std::size_t>(n - j)];
  ss.B = Eigen::MatrixXd::Zero(n, 1);
  ss.B(n - 1, 0) = 1.0;
  ss.C = Eigen::MatrixXd::Zero(1, n);
  const double d = b[0];
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(n - j);  // coefficient of s^j
    ss.C(0, j) = b[k] - d * a[k];
  }
  ss.D = Eigen::MatrixXd::Constant(1, 1, d);
  return ss;
}

void validate(const StateSpace& ss) {
  const auto n = ss.A.rows();
  if (n == 0 || ss.A.cols() != n) throw ModelError("A must be square and non-empty");
  if (ss.B.rows() != n || ss.B.cols() == 0) throw ModelError("B must have as many rows as A");
  if (ss.C.cols() != n || ss.C.rows() == 0) throw ModelError("C must have as many columns as A");
  if (ss.D.rows() != ss.C.rows() || ss.D.cols() != ss.B.cols())
    throw ModelError("D must be outputs x inputs");
  if (!ss.A.allFinite() || !ss.B.allFinite() || !ss.C.allFinite() || !ss.D.allFinite())
    throw ModelError("model has a non-finite entry");
}

ZohStep zoh(const StateSpace& ss, double dt) {
  const auto n = ss.states();
  const auto m = ss.inputs();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = ss.A * dt;
  M.topRightCorner(n, m) = ss.B * dt;
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

namespace {
// (exp(z) - 1) / z, accurate near z = 0.
std::complex<double> phi1(std::complex<double> z) {
  if (z.imag() == 0.0) {
    const double x = z.real();
    return x == 0.0 ? 1.0 : std::expm1(x) / x;
  }
  if (std::abs(z) < 1e-5) return 1.0 + z / 2.0 + z * z / 6.0 + z * z * z / 24.0;
  return (std::exp(z) - 1.0) / z;
}
}  // namespace

LtiPlant::LtiPlant(StateSpace ss) : ss_(std::move(ss)) {
  validate(ss_);
  const auto n = ss_.states();
  u_ = Eigen::VectorXd::Zero(ss_.inputs());
  x_ = Eigen::VectorXd::Zero(n);
  Eigen::EigenSolver<Eigen::MatrixXd> es(ss_.A);
  if (es.info() == Eigen::Success) {
    lambda_ = es.eigenvalues();
    V_ = es.eigenvectors();
    bool distinct = true;
    const double scale = 1.0 + lambda_.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = i + 1; j < n; ++j)
        if (std::abs(lambda_(i) - lambda_(j)) < 1e-6 * scale) distinct = false;
    if (distinct) {
      Eigen::JacobiSVD<CMat> svd(V_);
      const auto& s = svd.singularValues();
      const double cond = s(0) / s(s.size() - 1);
      if (std::isfinite(cond) && cond < 1e6) {
        modal_ = true;
        Vinv_ = V_.inverse();
        Vinv_B_ = Vinv_ * ss_.B.cast<std::complex<double>>();
        CV_ = ss_.C.cast<std::complex<double>>() * V_;
        z_ = CVec::Zero(n);
        bu_ = CVec::Zero(n);
      }
    }
  }
}

void LtiPlant::advance(double dt) noexcept {
  if (!(dt > 0.0)) return;
  if (modal_) {
    for (Eigen::Index i = 0; i < z_.size(); ++i) {
      const std::complex<double> ldt = lambda_(i) * dt;
      // Real modes (the common case) avoid the much slower complex exp.
      const std::complex<double> e =
          ldt.imag() == 0.0 ? std::complex<double>(std::exp(ldt.real())) : std::exp(ldt);
      z_(i) = e * z_(i) + phi1(ldt) * dt * bu_(i);
    }
    return;
  }
  const ZohStep s = zoh(ss_, dt);
  x_ = s.Phi * x_ + s.Gamma * u_;
}

void LtiPlant::set_input(const Eigen::VectorXd& u) {
  if (u.size() != ss_.inputs()) throw ModelError("input has the wrong size");
  u_ = u;
  if (!modal_) return;
  for (Eigen::Index i = 0; i < bu_.size(); ++i) {
    std::complex<double> acc = 0.0;
    for (Eigen::Index j = 0; j < u_.size(); ++j) acc += Vinv_B_(i, j) * u_(j);
    bu_(i) = acc;
  }
}

void LtiPlant::set_state(const Eigen::VectorXd& x) {
  if (x.size() != ss_.states()) throw ModelError("state has the wrong size");
  if (modal_)
    z_ = Vinv_ * x.cast<std::complex<double>>();
  else
    x_ = x;
}

Eigen::VectorXd LtiPlant::state() const {
  if (modal_) return (V_ * z_).real();
  return x_;
}

Eigen::VectorXd LtiPlant::output() const {
  return ss_.C * state() + ss_.D * u_;
}

double LtiPlant::output0() const {
  // The hot path: no temporaries.
  double y = 0.0;
  if (modal_) {
    for (Eigen::Index i = 0; i < z_.size(); ++i) y += (CV_(0, i) * z_(i)).real();
  } else {
    for (Eigen::Index i = 0; i < x_.size(); ++i) y += ss_.C(0, i) * x_(i);
  }
  for (Eigen::Index j = 0; j < u_.size(); ++j) y += ss_.D(0, j) * u_(j);
  return y;
}

}  // namespace fbsched::core
