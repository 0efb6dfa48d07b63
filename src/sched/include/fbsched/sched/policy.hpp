// SPDX-License-Identifier: Apache-2.0
#pragma once
// Scheduling policies: what a feedback scheduler decides at each invocation.
//
// A policy sees one Observation per FS invocation and writes the control
// tasks' next periods. It never reads a clock and does no I/O, so the same
// object runs in-process, inside the scheduler component, or in a benchmark.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fbsched::sched {

/// Ground truth that a real system cannot measure. Only policies whose
/// needs_truth() is true receive it (the ideal scheduler of eq. 4).
struct Truth {
  /// c_i(j): current execution time of each control task [s].
  std::vector<double> control_exec;
  /// U_others(j): utilisation of all non-control tasks.
  double others_utilisation = 0.0;
};

/// What the scheduler knows at invocation j.
struct Observation {
  /// j, the invocation index, starting at 0.
  std::uint64_t seq = 0;
  /// Virtual time of the invocation [s].
  double time = 0.0;
  /// Û(j), the measured (noisy, clipped to [0,1]) CPU utilisation.
  double measured_utilisation = 0.0;
  /// h_i(j-1): the control tasks' current periods [s].
  std::span<const double> periods;
  /// Measured by the executor's kernel: the mean execution time of each
  /// control task's jobs completed since the previous invocation [s], 0 for a
  /// task with none (a real kernel can time its jobs; Xia et al. assume it
  /// cannot, so only fcu, elastic and fbff read this). May be empty.
  std::span<const double> exec_times;
  /// The non-control load's current mode, as its tasks announce it: their
  /// nominal utilisation. Read only by fbff (Cervin et al.'s feedforward).
  double load_utilisation = 0.0;
  /// Present only for policies that need it.
  const Truth* truth = nullptr;
};

/// ec at the first invocation, for the policies that use ec = e(j) - e(j-1):
/// zero (e(-1) = e(0), so ec(0) = 0) or error (e(-1) = 0, so ec(0) = e(0)).
enum class FirstEc { zero, error };

/// Settings shared by every policy, plus the policy-specific ones.
struct PolicySpec {
  /// Registry name: open, ideal, ffs, ffs-online, ...
  std::string name = "ffs";
  /// U_R, the utilisation set point, in (0, 1].
  double u_ref = 0.85;
  /// h_i,max for each control task [s]; periods never exceed it.
  std::vector<double> h_max;
  /// Look-up table for `ffs`: a file path, or "paper" for the shipped Table 2.
  std::string table = "paper";
  /// Fuzzy design (FLL or FIS) for `ffs-online` and table generation.
  std::string design;
  /// Input scaling factors GE, GEC and output factor GRF (paper §4).
  double ge = 20.0;
  double gec = 20.0;
  double grf = 1.0 / 14.0;
  /// ec(0) for the fuzzy policies (ffs, ffs-online).
  FirstEc first_ec = FirstEc::zero;
  /// Nominal period of each control task [s] (the scenario's `period`):
  /// elastic's h_min and fbff's h_nom.
  std::vector<double> h_nominal;
  /// fcu: the PI gains on e = U_R - Û of Lu et al.'s utilisation controller,
  /// dB(j) = kp (e(j) - e(j-1)) + ki e(j) (docs/policies.md).
  double fcu_kp = 0.0;
  double fcu_ki = 0.75;
  /// Forgetting factor of the execution-time estimate of fcu, elastic and fbff:
  /// c^_i <- lambda c^_i + (1 - lambda) c_i(measured), in [0, 1).
  double exec_lambda = 0.5;
  /// elastic: each control task's elastic coefficient e_i >= 0 (0: rigid);
  /// empty means 1 for every task.
  std::vector<double> elastic;
};

/// ec(j) = e(j) - e(j-1), with ec(0) as `spec.first_ec` says (has_prev false at j = 0).
[[nodiscard]] inline double error_change(const PolicySpec& spec, double e, bool has_prev,
                                         double prev_e) noexcept {
  if (has_prev) return e - prev_e;
  return spec.first_ec == FirstEc::error ? e : 0.0;
}

/// A feedback-scheduling policy. Not thread-safe: one object per executor.
class Policy {
 public:
  virtual ~Policy() = default;
  /// Registry name of this policy.
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
  /// True if the policy needs Observation::truth (a diagnostic input).
  [[nodiscard]] virtual bool needs_truth() const noexcept { return false; }
  /// False for open loop: the executor then runs no FS task at all.
  [[nodiscard]] virtual bool invoked() const noexcept { return true; }
  /// Writes the next periods h_i(j) into `next` (same size as obs.periods).
  /// Never throws; never allocates on the hot path.
  virtual void decide(const Observation& obs, std::span<double> next) noexcept = 0;
  /// Forgets all history (e(j-1) and the like).
  virtual void reset() noexcept {}
};

/// A policy of the paper's form: h_i(j) = min(h_i,max, eta(j) * h_i(j-1)).
class RescalingPolicy : public Policy {
 public:
  explicit RescalingPolicy(PolicySpec spec) : spec_(std::move(spec)) {}
  // Inline, like the rest of the interface, so that a policy plug-in links no
  // fbsched library (docs/plugins.md).
  void decide(const Observation& obs, std::span<double> next) noexcept final {
    const double eta = rescale(obs);
    for (std::size_t i = 0; i < next.size(); ++i) {
      const double h_max = i < spec_.h_max.size() ? spec_.h_max[i] : obs.periods[i];
      next[i] = std::min(h_max, eta * obs.periods[i]);
    }
  }
  /// eta(j), the period rescaling factor.
  [[nodiscard]] virtual double rescale(const Observation& obs) noexcept = 0;
  [[nodiscard]] const PolicySpec& spec() const noexcept { return spec_; }

 private:
  PolicySpec spec_;
};

/// Thrown for an unknown policy name or a bad policy setting.
class PolicyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using PolicyFactory = std::function<std::unique_ptr<Policy>(const PolicySpec&)>;

/// Name -> factory. Libraries with more policies add theirs explicitly
/// (e.g. fbsched::fuzzy::register_policies), so nothing depends on static
/// initialisation order.
class PolicyRegistry {
 public:
  /// A registry holding the built-in policies: open, ideal, ffs.
  static PolicyRegistry builtin();
  void add(std::string name, PolicyFactory factory);
  /// Throws PolicyError naming the unknown policy and listing the known ones.
  [[nodiscard]] std::unique_ptr<Policy> create(const PolicySpec& spec) const;
  [[nodiscard]] bool contains(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> names() const;

 private:
  std::map<std::string, PolicyFactory, std::less<>> factories_;
};

}  // namespace fbsched::sched
