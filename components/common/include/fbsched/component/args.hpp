// SPDX-License-Identifier: Apache-2.0
#pragma once
// A small command-line parser shared by fbsched's executables: positional
// arguments plus `--key value` options and `--flag`s, with typed getters that
// name the option in their errors.

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fbsched::component {

/// A usage error: the caller prints it with the usage text and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  /// Throws UsageError for an unknown option or a missing value.
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& with_value,
       const std::vector<std::string>& flags);

  [[nodiscard]] const std::vector<std::string>& positional() const noexcept { return positional_; }
  [[nodiscard]] std::optional<std::string> get(const std::string& key) const;
  [[nodiscard]] bool has(const std::string& key) const { return options_.count(key) > 0; }
  /// The option as a finite number in [lo, hi], if given.
  [[nodiscard]] std::optional<double> number(const std::string& key, double lo, double hi) const;
  /// The option as an unsigned integer, if given.
  [[nodiscard]] std::optional<std::uint64_t> uint(const std::string& key,
                                                  std::uint64_t max = UINT64_MAX) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> options_;
};

/// Parses a finite number in [lo, hi]; `what` names it in the error.
double parse_number(const std::string& what, const std::string& text, double lo, double hi);
/// Splits "a,b,c".
std::vector<std::string> split_list(const std::string& s);

}  // namespace fbsched::component
