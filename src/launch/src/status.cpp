// SPDX-License-Identifier: Apache-2.0
#include "fbsched/launch/status.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

namespace fbsched::launch {

namespace {
constexpr std::array<std::pair<State, std::string_view>, 7> kNames{{
    {State::starting, "starting"},
    {State::ready, "ready"},
    {State::running, "running"},
    {State::degraded, "degraded"},
    {State::stopping, "stopping"},
    {State::stopped, "stopped"},
    {State::failed, "failed"},
}};

bool is_space(char c) {
  return c == ' ' || c == '\t';
}

// Next whitespace-separated word of `s` from `pos`, advancing `pos`.
std::string_view word(std::string_view s, std::size_t& pos) {
  while (pos < s.size() && is_space(s[pos])) ++pos;
  const std::size_t begin = pos;
  while (pos < s.size() && !is_space(s[pos])) ++pos;
  return s.substr(begin, pos - begin);
}
}  // namespace

std::string_view to_string(State s) noexcept {
  for (const auto& [state, name] : kNames)
    if (state == s) return name;
  return "?";
}

std::optional<StatusLine> parse_status(std::string_view line) {
  std::size_t pos = 0;
  if (word(line, pos) != "@status") return std::nullopt;
  StatusLine out;
  const std::string_view state = word(line, pos);
  bool known = false;
  for (const auto& [s, name] : kNames) {
    if (name == state) {
      out.state = s;
      known = true;
    }
  }
  if (!known) return std::nullopt;
  const std::string_view t = word(line, pos);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out.virtual_time);
  if (t.empty() || ec != std::errc{} || end != t.data() + t.size() ||
      !std::isfinite(out.virtual_time))
    return std::nullopt;
  while (pos < line.size() && is_space(line[pos])) ++pos;
  std::size_t last = line.size();
  while (last > pos && is_space(line[last - 1])) --last;
  out.message = std::string(line.substr(pos, last - pos));
  return out;
}

}  // namespace fbsched::launch
