// SPDX-License-Identifier: Apache-2.0
#pragma once
// The status protocol between components and the launcher: a component prints
//   @status <state> <virtual_time_seconds> [free text]
// on stdout. Any other line is ordinary log output.

#include <optional>
#include <string>
#include <string_view>

namespace fbsched::launch {

/// The states a component may report, in lifecycle order.
enum class State { starting, ready, running, degraded, stopping, stopped, failed };

[[nodiscard]] std::string_view to_string(State s) noexcept;

struct StatusLine {
  State state = State::starting;
  /// Virtual time [s] the component has reached.
  double virtual_time = 0.0;
  /// The rest of the line, trimmed; may be empty.
  std::string message;
};

/// Parses one output line (without its newline). Returns nullopt for an
/// ordinary line, including a malformed `@status` line (unknown state, or a
/// virtual time that is not a finite number), so a bad status never stops a run.
[[nodiscard]] std::optional<StatusLine> parse_status(std::string_view line);

}  // namespace fbsched::launch
