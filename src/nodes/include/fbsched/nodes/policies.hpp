// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <span>
#include <string>
#include <string_view>

#include "fbsched/config/scenario.hpp"
#include "fbsched/sched/policy.hpp"

namespace fbsched::nodes {
/// Every policy this build knows: the built-in ones plus the fuzzy library's.
[[nodiscard]] sched::PolicyRegistry policy_registry();
/// One line about a policy of policy_registry() or of a loaded plug-in; empty for a name it
/// does not describe.
[[nodiscard]] std::string policy_description(std::string_view name);
/// policy_registry() plus each scenario's policy plug-in (scheduler.policy_plugin,
/// docs/plugins.md). A scenario whose policy name is empty gets its plug-in's.
/// Throws plugin::PluginError naming the plug-in's file.
[[nodiscard]] sched::PolicyRegistry policy_registry(std::span<config::Scenario> scenarios);
[[nodiscard]] sched::PolicyRegistry policy_registry(config::Scenario& scenario);
}  // namespace fbsched::nodes
