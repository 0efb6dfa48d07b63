// SPDX-License-Identifier: Apache-2.0
#pragma once
// Command acceptance: the one place that judges a scheduler's command. A
// scheduler port offers each candidate it receives once; the executor then
// resolves the invocation's outcome once. Lockstep accepts exactly the
// answer to the report; real time accepts the newest answer to any report
// up to this one, holds the periods while none comes, and falls back only
// after `fallback_after` invocations in a row without one.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/sim/ports.hpp"

namespace fbsched::sim {

struct AcceptanceSettings {
  bool realtime = false;
  std::uint32_t fallback_after = 5;
  /// Each control task's lower period bound, in control order (issue 10);
  /// empty: only the kernel's 1 ns floor.
  std::vector<double> h_min{};
  /// The schedulers (Command::sender) this executor obeys; empty: any, i.e.
  /// whichever writer owns the command instance.
  std::vector<std::string> bound{};
};

/// What an invocation did with the scheduler's answer: the command was
/// applied; no valid answer came and the fallback (docs/deploy.md) was applied
/// instead; every candidate was refused (fallback too); or (real time only)
/// no new command came since the last invocation, so the periods stay.
/// Invocation::outcome, and CommandAcceptance::resolve()'s result.
enum class Outcome : std::uint8_t { applied, no_answer, rejected, held };
/// "applied", "no_answer", "rejected" or "held", as scheduler.csv writes it.
[[nodiscard]] const char* to_string(Outcome o) noexcept;

/// What a scheduler port found for one report.
struct Answer {
  /// An accepted command, if one came.
  std::optional<Command> command;
  /// Some candidate was offered and refused.
  bool rejected = false;
};

class CommandAcceptance {
 public:
  /// `h_max`: each control task's upper period bound, in control order.
  CommandAcceptance(std::vector<double> h_max, AcceptanceSettings settings);

  /// Judges one candidate for report `report_seq`: nullopt if acceptable,
  /// else why not. Counts every refusal. First whether its sender is bound,
  /// then its values (count, finite, >= h_min, <= h_max), then its seq.
  [[nodiscard]] std::optional<std::string> offer(const Command& c, std::uint64_t report_seq);
  /// A command addressed to another executor: never applied, only counted.
  void count_foreign() noexcept { ++foreign_; }
  /// A candidate refused without judging it (e.g. a second answer to one report).
  void count_rejected() noexcept { ++rejected_; }

  /// The invocation's outcome for the port's answer (called once per invocation).
  [[nodiscard]] Outcome resolve(const Answer& a);

  [[nodiscard]] std::uint64_t rejected() const noexcept { return rejected_; }
  [[nodiscard]] std::uint64_t foreign() const noexcept { return foreign_; }
  [[nodiscard]] const AcceptanceSettings& settings() const noexcept { return settings_; }
  /// Whether `sender` is one of the bound schedulers (always, with none bound).
  [[nodiscard]] bool bound(const std::string& sender) const;

 private:
  std::vector<double> h_max_;
  AcceptanceSettings settings_;
  std::uint64_t last_applied_ = 0;  // real time: seq + 1 of the last command applied
  std::uint32_t without_command_ = 0;
  std::uint64_t rejected_ = 0, foreign_ = 0;
};

}  // namespace fbsched::sim
