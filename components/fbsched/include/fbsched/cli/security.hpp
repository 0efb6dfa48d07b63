// SPDX-License-Identifier: Apache-2.0
#pragma once
// `fbsched security init DIR DEPLOYMENT`: the DDS Security material of a
// deployment (docs/security.md).
#include <ostream>

#include "fbsched/component/cli.hpp"

namespace fbsched::cli {
void add_security_init(component::Cli& c);
int security_init(const component::Cli& a, std::ostream& out);
}  // namespace fbsched::cli
