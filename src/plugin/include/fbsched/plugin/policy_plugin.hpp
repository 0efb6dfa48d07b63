// SPDX-License-Identifier: Apache-2.0
#pragma once
// The policy plug-in ABI (docs/plugins.md). A plug-in is a shared library
// that provides one scheduling policy. It is written against the installed
// headers, links no fbsched library (target fbsched::plugin_api carries the
// headers only), and is loaded at run time: `--policy-plugin FILE`, or
// `scheduler: {policy: {plugin: FILE}}` in a scenario.
//
// The ABI is the policy interface of fbsched/sched/policy.hpp (Policy,
// RescalingPolicy, Observation, Truth, PolicySpec) plus one extern "C"
// symbol, `fbsched_policy_plugin`, returning the descriptor below. The
// loader reads the descriptor's ABI number first, then checks the fbsched
// version, the C++ library ABI and the sizes of the interface types, and
// refuses a plug-in that differs in any of them before calling into it.
//
//   class MyPolicy : public fbsched::sched::RescalingPolicy { ... };
//   FBSCHED_POLICY_PLUGIN(MyPolicy, "my-policy", "one line saying what it does")

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <new>

#include "fbsched/sched/policy.hpp"
#include "fbsched/version.hpp"

/// Bumped whenever Policy, Observation, Truth, PolicySpec or PolicyPluginInfo change.
#define FBSCHED_POLICY_PLUGIN_ABI 1

namespace fbsched::plugin {

/// The symbol every plug-in exports (FBSCHED_POLICY_PLUGIN defines it).
inline constexpr const char* kPolicyPluginSymbol = "fbsched_policy_plugin";

/// The C++ standard library's ABI: std::string and std::vector cross the boundary.
inline constexpr const char* kCxxAbi =
#if defined(_LIBCPP_VERSION)
    "libc++";
#elif defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI
    "libstdc++ cxx11";
#elif defined(__GLIBCXX__)
    "libstdc++ pre-cxx11";
#else
    "unknown";
#endif

/// What `fbsched_policy_plugin()` returns. `abi` comes first so that any
/// version of the loader can read it; the layout behind it is ABI-specific.
struct PolicyPluginInfo {
  /// FBSCHED_POLICY_PLUGIN_ABI when the plug-in was built.
  std::uint32_t abi;
  /// sizeof(PolicyPluginInfo), and of the interface types, when it was built.
  std::uint32_t info_size, spec_size, observation_size, truth_size;
  /// fbsched::kVersion it was built against: the major and minor must match.
  const char* fbsched_version;
  /// kCxxAbi when it was built.
  const char* cxx_abi;
  /// The policy's registry name (letters, digits, '-', '_', '.') and a one-line description.
  const char* name;
  const char* description;
  /// A new policy for `spec` (the caller owns it), or null with the reason
  /// written into `error` (at most `error_size` bytes, NUL-terminated).
  sched::Policy* (*create)(const sched::PolicySpec& spec, char* error,
                           std::size_t error_size) noexcept;
};

/// The descriptor of a plug-in whose policy class P is constructible from a
/// `const sched::PolicySpec&`. Exceptions from P's constructor become `error`.
template <class P>
[[nodiscard]] constexpr PolicyPluginInfo describe_policy(const char* name,
                                                         const char* description) noexcept {
  return PolicyPluginInfo{FBSCHED_POLICY_PLUGIN_ABI,
                          sizeof(PolicyPluginInfo),
                          sizeof(sched::PolicySpec),
                          sizeof(sched::Observation),
                          sizeof(sched::Truth),
                          kVersion.data(),
                          kCxxAbi,
                          name,
                          description,
                          [](const sched::PolicySpec& spec, char* error,
                             std::size_t error_size) noexcept -> sched::Policy* {
                            try {
                              return new P(spec);
                            } catch (const std::exception& e) {
                              std::snprintf(error, error_size, "%s", e.what());
                            } catch (...) {
                              std::snprintf(error, error_size, "unknown exception");
                            }
                            return nullptr;
                          }};
}

}  // namespace fbsched::plugin

/// Defines the plug-in's one exported symbol for policy class `POLICY`.
#define FBSCHED_POLICY_PLUGIN(POLICY, NAME, DESCRIPTION)                                       \
  extern "C" __attribute__((visibility("default"))) const ::fbsched::plugin::PolicyPluginInfo* \
  fbsched_policy_plugin() noexcept {                                                           \
    static constexpr ::fbsched::plugin::PolicyPluginInfo info =                                \
        ::fbsched::plugin::describe_policy<POLICY>(NAME, DESCRIPTION);                         \
    return &info;                                                                              \
  }
