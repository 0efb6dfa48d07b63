// SPDX-License-Identifier: Apache-2.0
#include "fbsched/core/exec_time.hpp"

namespace fbsched::core {

double ExecProfile::mean_at(double t) const noexcept {
  double m = segments.empty() ? 0.0 : segments.front().mean;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const auto& s = segments[k];
    if (t < s.start) break;
    m = s.mean;
    if (linear && k + 1 < segments.size() && t < segments[k + 1].start) {
      const auto& n = segments[k + 1];
      return s.mean + (n.mean - s.mean) * (t - s.start) / (n.start - s.start);
    }
  }
  return m;
}

}  // namespace fbsched::core
