// SPDX-License-Identifier: Apache-2.0
#include "fbsched/plugin/loader.hpp"

#include <dlfcn.h>

#include <map>
#include <mutex>
#include <string_view>

#include "fbsched/plugin/policy_plugin.hpp"

namespace fbsched::plugin {
namespace {

// "0.2.0" -> "0.2": before 1.0 a minor version may change the interface types.
std::string_view major_minor(std::string_view v) {
  const auto dot = v.find('.');
  if (dot == std::string_view::npos) return v;
  const auto dot2 = v.find('.', dot + 1);
  return v.substr(0, dot2);
}

bool valid_name(std::string_view n) {
  if (n.empty() || n.size() > 64) return false;
  for (char c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
          c == '_' || c == '.'))
      return false;
  return true;
}

// Checks everything the host relies on before the plug-in's code runs.
const PolicyPluginInfo* open_plugin(const std::filesystem::path& file) {
  const std::string f = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw PluginError(f + ": no such policy plug-in file");
  // dlopen searches the library path for a bare name; a plug-in is a file.
  const std::string open_name = file.has_parent_path() ? f : "./" + f;
  void* handle = ::dlopen(open_name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    throw PluginError(f +
                      ": cannot load policy plug-in: " + (why != nullptr ? why : "dlopen failed"));
  }
  // Never dlclose: a policy it created may outlive every registry.
  using Entry = const PolicyPluginInfo* (*)() noexcept;
  void* sym = ::dlsym(handle, kPolicyPluginSymbol);
  if (sym == nullptr)
    throw PluginError(f + ": not a policy plug-in (no symbol " + kPolicyPluginSymbol +
                      "; define it with FBSCHED_POLICY_PLUGIN)");
  const auto* info = reinterpret_cast<Entry>(sym)();
  const std::string host_version(kVersion);
  const std::string rebuild = " (rebuild it against fbsched " + host_version + ")";
  if (info == nullptr) throw PluginError(f + ": " + kPolicyPluginSymbol + "() returned null");
  if (info->abi != FBSCHED_POLICY_PLUGIN_ABI)
    throw PluginError(f + ": policy plug-in ABI " + std::to_string(info->abi) +
                      ", this fbsched loads ABI " + std::to_string(FBSCHED_POLICY_PLUGIN_ABI) +
                      rebuild);
  if (info->info_size != sizeof(PolicyPluginInfo) || info->spec_size != sizeof(sched::PolicySpec) ||
      info->observation_size != sizeof(sched::Observation) ||
      info->truth_size != sizeof(sched::Truth))
    throw PluginError(f + ": policy plug-in built with other interface types" + rebuild);
  const std::string_view built(info->fbsched_version != nullptr ? info->fbsched_version : "?");
  if (major_minor(built) != major_minor(kVersion))
    throw PluginError(f + ": policy plug-in built against fbsched " + std::string(built) +
                      ", this is fbsched " + host_version + rebuild);
  const std::string_view cxx(info->cxx_abi != nullptr ? info->cxx_abi : "?");
  if (cxx != kCxxAbi)
    throw PluginError(f + ": policy plug-in built for C++ library ABI '" + std::string(cxx) +
                      "', this fbsched uses '" + kCxxAbi + "'");
  if (info->name == nullptr || !valid_name(info->name))
    throw PluginError(f + ": policy plug-in has an invalid policy name '" +
                      (info->name != nullptr ? info->name : "") +
                      "' (letters, digits, '-', '_', '.'; at most 64)");
  if (info->create == nullptr) throw PluginError(f + ": policy plug-in has no create function");
  return info;
}

// Every plug-in loaded so far, by canonical file.
std::mutex g_loaded_mutex;
std::map<std::filesystem::path, const PolicyPluginInfo*> g_loaded;

}  // namespace

PolicyPlugin load_policy_plugin(const std::filesystem::path& file) {
  auto& mutex = g_loaded_mutex;
  auto& loaded = g_loaded;
  std::error_code ec;
  auto key = std::filesystem::weakly_canonical(file, ec);
  if (ec) key = file;
  const PolicyPluginInfo* info = nullptr;
  {
    const std::lock_guard lock(mutex);
    auto it = loaded.find(key);
    if (it == loaded.end()) it = loaded.emplace(key, open_plugin(file)).first;
    info = it->second;
  }
  PolicyPlugin p;
  p.file = file;
  p.name = info->name;
  p.description = info->description != nullptr ? info->description : "";
  p.factory = [info, where = file.string()](const sched::PolicySpec& spec) {
    char error[512] = "";
    sched::Policy* policy = info->create(spec, error, sizeof error);
    if (policy == nullptr)
      throw sched::PolicyError(where + ": policy '" + info->name +
                               "': " + (error[0] != '\0' ? error : "could not be created"));
    return std::unique_ptr<sched::Policy>(policy);
  };
  return p;
}

std::string loaded_description(std::string_view name) {
  const std::lock_guard lock(g_loaded_mutex);
  for (const auto& [file, info] : g_loaded)
    if (name == info->name) return info->description != nullptr ? info->description : "";
  return "";
}

std::string add_policy_plugin(sched::PolicyRegistry& registry, const std::filesystem::path& file) {
  static std::mutex mutex;
  // Which file each plug-in policy came from, so that adding the same plug-in
  // twice is harmless and a name clash is not.
  static std::map<std::string, std::filesystem::path, std::less<>> origin;
  auto p = load_policy_plugin(file);
  std::error_code ec;
  auto canon = std::filesystem::weakly_canonical(file, ec);
  if (ec) canon = file;
  const std::lock_guard lock(mutex);
  if (registry.contains(p.name)) {
    const auto it = origin.find(p.name);
    if (it == origin.end() || it->second != canon)
      throw PluginError(file.string() + ": policy plug-in '" + p.name +
                        "' has the name of a policy this fbsched already has");
    return p.name;
  }
  origin[p.name] = canon;
  registry.add(p.name, std::move(p.factory));
  return p.name;
}

}  // namespace fbsched::plugin
