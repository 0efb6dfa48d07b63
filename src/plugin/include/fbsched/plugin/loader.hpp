// SPDX-License-Identifier: Apache-2.0
#pragma once
// Loading policy plug-ins (docs/plugins.md): dlopen, the ABI checks, and a
// factory for the policy registry.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fbsched/sched/policy.hpp"

namespace fbsched::plugin {

/// A plug-in that cannot be used. The message is one line and starts with
/// the file: "FILE: not a policy plug-in (no symbol fbsched_policy_plugin)".
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A loaded plug-in's policy.
struct PolicyPlugin {
  std::filesystem::path file;  ///< as given
  std::string name, description;
  sched::PolicyFactory factory;  ///< throws sched::PolicyError naming the file
};

/// Loads a policy plug-in and checks its ABI. A file is loaded once per
/// process and never unloaded (policies it created may outlive any
/// registry), so loading it again returns the same plug-in. Thread-safe.
/// Throws PluginError for a missing or unloadable file, a missing symbol, or
/// a plug-in built for another ABI, fbsched version or C++ library.
[[nodiscard]] PolicyPlugin load_policy_plugin(const std::filesystem::path& file);

/// The description of a loaded plug-in's policy `name`; empty if no loaded plug-in has it.
[[nodiscard]] std::string loaded_description(std::string_view name);

/// load_policy_plugin() and adds its policy to `registry`; returns the
/// policy's name. Throws PluginError if `registry` has a policy of that name
/// that did not come from this file.
std::string add_policy_plugin(sched::PolicyRegistry& registry, const std::filesystem::path& file);

}  // namespace fbsched::plugin
