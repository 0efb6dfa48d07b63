// SPDX-License-Identifier: Apache-2.0
#include "fbsched/component/args.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace fbsched::component {

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& with_value,
           const std::vector<std::string>& flags) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a.size() == 2) {
      positional_.push_back(a);
      continue;
    }
    std::optional<std::string> inline_value;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      inline_value = a.substr(eq + 1);
      a.erase(eq);
    }
    if (std::find(flags.begin(), flags.end(), a) != flags.end() && !inline_value) {
      options_[a] = "1";
    } else if (std::find(with_value.begin(), with_value.end(), a) != with_value.end()) {
      if (inline_value) {
        options_[a] = *inline_value;
      } else {
        if (i + 1 >= argv.size()) throw UsageError(a + " needs a value");
        options_[a] = argv[++i];
      }
    } else {
      throw UsageError("unknown option " + a);
    }
  }
}

std::optional<std::string> Args::get(const std::string& key) const {
  const auto it = options_.find(key);
  return it == options_.end() ? std::nullopt : std::optional(it->second);
}

double parse_number(const std::string& what, const std::string& text, double lo, double hi) {
  double v = 0.0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || p != text.data() + text.size() || !std::isfinite(v))
    throw UsageError(what + ": '" + text + "' is not a number");
  if (v < lo || v > hi)
    throw UsageError(what + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v;
}

std::optional<double> Args::number(const std::string& key, double lo, double hi) const {
  const auto v = get(key);
  if (!v) return std::nullopt;
  return parse_number(key, *v, lo, hi);
}

std::optional<std::uint64_t> Args::uint(const std::string& key, std::uint64_t max) const {
  const auto v = get(key);
  if (!v) return std::nullopt;
  std::uint64_t x = 0;
  const auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc{} || p != v->data() + v->size())
    throw UsageError(key + ": '" + *v + "' is not a non-negative integer");
  if (x > max) throw UsageError(key + ": " + *v + " exceeds " + std::to_string(max));
  return x;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto end = s.find(',', start);
    out.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace fbsched::component
