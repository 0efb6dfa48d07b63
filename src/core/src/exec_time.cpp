// SPDX-License-Identifier: Apache-2.0
#include "fbsched/core/exec_time.hpp"

namespace fbsched::core {

double ExecProfile::mean_at(double t) const noexcept {
  double m = segments.empty() ? 0.0 : segments.front().mean;
  for (const auto& s : segments) {
    if (t >= s.start)
      m = s.mean;
    else
      break;
  }
  return m;
}

}  // namespace fbsched::core
