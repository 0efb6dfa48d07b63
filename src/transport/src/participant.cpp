// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fbsched/transport/transport.hpp>
#include <mutex>

namespace fbsched::transport {
namespace detail {

void register_builtin_backends(BackendRegistry& registry);  // generated
void register_inproc_backend(BackendRegistry& registry);    // inproc/backend.cpp
extern const char* const build_default_vendor;              // generated

namespace {
std::optional<std::string_view> non_empty(std::optional<std::string_view> value) {
  if (value && !value->empty()) return value;
  return std::nullopt;
}

std::optional<std::string_view> env(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr) return std::nullopt;
  return non_empty(std::string_view(value));
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}
}  // namespace

BackendRegistry& BackendRegistry::instance() {
  // Filled on first use, so no static-initialisation order is involved.
  static BackendRegistry* registry = [] {
    auto* r = new BackendRegistry();  // never destroyed: participants may outlive main's statics
    register_builtin_backends(*r);
    register_inproc_backend(*r);
    return r;
  }();
  return *registry;
}

Backend* BackendRegistry::find(std::string_view name) const {
  for (const auto& b : backends_) {
    if (b->name() == name) return b.get();
  }
  return nullptr;
}

std::vector<std::string> BackendRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& b : backends_) out.emplace_back(b->name());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace detail

std::vector<std::string> available_vendors() {
  return detail::BackendRegistry::instance().names();
}

std::string_view default_vendor() noexcept {
  return detail::build_default_vendor;
}

std::string_view to_string(VendorSource source) noexcept {
  switch (source) {
    case VendorSource::command_line:
      return "--dds-vendor";
    case VendorSource::environment:
      return "FBSCHED_DDS_VENDOR";
    case VendorSource::deployment:
      return "deployment";
    case VendorSource::build_default:
      return "build default";
  }
  return "unknown";
}

VendorChoice select_vendor(std::optional<std::string_view> command_line,
                           std::optional<std::string_view> deployment) {
  VendorChoice choice;
  if (auto v = detail::non_empty(command_line)) {
    choice = {std::string(*v), VendorSource::command_line};
  } else if (auto e = detail::env("FBSCHED_DDS_VENDOR")) {
    choice = {std::string(*e), VendorSource::environment};
  } else if (auto d = detail::non_empty(deployment)) {
    choice = {std::string(*d), VendorSource::deployment};
  } else {
    choice = {std::string(default_vendor()), VendorSource::build_default};
  }
  if (detail::BackendRegistry::instance().find(choice.vendor) == nullptr) {
    throw TransportError("unknown or unavailable DDS vendor '" + choice.vendor + "' (from " +
                         std::string(to_string(choice.source)) +
                         "); available: " + detail::join(available_vendors()));
  }
  detail::log("DDS vendor: " + choice.vendor + " (from " + std::string(to_string(choice.source)) +
              ")");
  return choice;
}

namespace {
std::uint32_t parse_domain(std::string_view text, std::string_view origin) {
  std::uint32_t value = 0;
  const auto* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  // Both vendors derive UDP ports from the domain id; above 232 they overflow.
  if (ec != std::errc() || ptr != end || value > 232) {
    throw TransportError(std::string(origin) + ": bad DDS domain id '" + std::string(text) +
                         "' (expected an integer 0..232)");
  }
  return value;
}
}  // namespace

std::string partition_for(std::string_view run_id) {
  return run_id.empty() ? std::string() : "fbsched.run." + std::string(run_id);
}

void check_run_id(std::string_view run_id, std::string_view origin) {
  const bool ok = !run_id.empty() && run_id.size() <= 32 &&
                  std::all_of(run_id.begin(), run_id.end(), [](char c) {
                    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                           (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
                  });
  if (!ok)
    throw TransportError(std::string(origin) + ": bad run id '" + std::string(run_id) +
                         "' (expected 1..32 characters of A-Z a-z 0-9 _ . -)");
}

TransportArgs extract_transport_args(std::vector<std::string>& args) {
  TransportArgs out;
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto take = [&](std::string_view flag) -> std::optional<std::string> {
      if (arg == flag) {
        if (i + 1 >= args.size()) throw TransportError(std::string(flag) + " needs a value");
        return args[++i];
      }
      if (arg.size() > flag.size() && arg.compare(0, flag.size(), flag) == 0 &&
          arg[flag.size()] == '=') {
        return arg.substr(flag.size() + 1);
      }
      return std::nullopt;
    };
    if (auto v = take("--dds-vendor")) {
      out.vendor = *v;
    } else if (auto d = take("--dds-domain")) {
      out.domain_id = parse_domain(*d, "--dds-domain");
    } else if (auto q = take("--qos-file")) {
      out.qos_file = *q;
    } else if (auto r = take("--run-id")) {
      check_run_id(*r, "--run-id");
      out.run_id = *r;
    } else {
      rest.push_back(arg);
    }
  }
  args = std::move(rest);
  return out;
}

ParticipantOptions participant_options(const TransportArgs& args,
                                       std::optional<std::string_view> deployment_vendor,
                                       std::string name,
                                       std::optional<std::uint32_t> deployment_domain) {
  ParticipantOptions opts;
  opts.vendor = select_vendor(args.vendor, deployment_vendor).vendor;
  // The domain in the vendor's order: flag, environment, deployment, 0.
  const char* domain_from = "default";
  if (args.domain_id) {
    opts.domain_id = *args.domain_id;
    domain_from = "--dds-domain";
  } else if (auto e = detail::env("FBSCHED_DDS_DOMAIN")) {
    opts.domain_id = parse_domain(*e, "FBSCHED_DDS_DOMAIN");
    domain_from = "FBSCHED_DDS_DOMAIN";
  } else if (deployment_domain) {
    opts.domain_id = *deployment_domain;
    domain_from = "deployment";
  }
  detail::log("DDS domain: " + std::to_string(opts.domain_id) + " (from " + domain_from + ")");
  if (args.qos_file) {
    opts.qos = QosLibrary::load_file(*args.qos_file);
  } else if (auto q = detail::env("FBSCHED_QOS_FILE")) {
    opts.qos = QosLibrary::load_file(std::string(*q));
  } else {
    opts.qos = QosLibrary::builtin();
  }
  if (args.run_id) {
    opts.run_id = *args.run_id;
  } else if (auto r = detail::env("FBSCHED_RUN_ID")) {
    check_run_id(*r, "FBSCHED_RUN_ID");
    opts.run_id = std::string(*r);
  }
  if (!opts.run_id.empty()) detail::log("run id: " + opts.run_id);
  opts.name = std::move(name);
  return opts;
}

Participant::Participant(ParticipantOptions options) {
  if (options.vendor.empty()) options.vendor = select_vendor(std::nullopt, std::nullopt).vendor;
  auto* backend = detail::BackendRegistry::instance().find(options.vendor);
  if (backend == nullptr) {
    throw TransportError("unknown or unavailable DDS vendor '" + options.vendor +
                         "'; available: " + detail::join(available_vendors()));
  }
  if (options.domain_id > 232) {
    throw TransportError("bad DDS domain id " + std::to_string(options.domain_id) +
                         " (expected 0..232)");
  }
  vendor_ = options.vendor;
  domain_id_ = options.domain_id;
  if (!options.run_id.empty()) check_run_id(options.run_id, "run id");
  run_id_ = options.run_id;
  qos_ = options.qos ? std::move(options.qos) : QosLibrary::builtin();
  impl_ =
      backend->create_participant({options.domain_id, options.name, partition_for(options.run_id)});
}

}  // namespace fbsched::transport
