// SPDX-License-Identifier: Apache-2.0
#pragma once
// Every policy this build knows (the node library's registry), for the CLI.
#include "fbsched/nodes/policies.hpp"

namespace fbsched::component {
using nodes::policy_registry;
}  // namespace fbsched::component
