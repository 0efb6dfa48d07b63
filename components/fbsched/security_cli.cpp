// SPDX-License-Identifier: Apache-2.0
// fbsched security init DIR DEPLOYMENT (docs/security.md).
#include <filesystem>
#include <iostream>

#include "fbsched/cli/security.hpp"
#include "fbsched/launch/deployment.hpp"
#include "fbsched/security/security.hpp"

namespace fbsched::cli {
namespace {
namespace fs = std::filesystem;

fs::path self_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : self.parent_path();
}
}  // namespace

void add_security_init(component::Cli& c) {
  c.positional("DIR", "directory to write (created; an existing CA in DIR/ca is reused)")
      .positional("DEPLOYMENT", "deployment file: one identity per process")
      .repeatable("--monitor", "NAME[:VENDOR]",
                  "also an identity that may read every topic and write none (repeatable)")
      .option("--days", "N", "validity of the identities and permissions, days (default 365)")
      .flag("--new-ca", "replace the CA (every identity signed by the old one stops working)")
      .flag("--quiet", "print nothing on success");
}

int security_init(const component::Cli& a, std::ostream& out) {
  const fs::path dir = *a.get("DIR");
  launch::Deployment d;
  try {
    d = launch::load_deployment(*a.get("DEPLOYMENT"), self_dir());
  } catch (const launch::ConfigError& e) {
    throw component::UsageError(e.what());  // a bad deployment: exit 2, as fbsched-launch
  }
  std::vector<security::Identity> ids;
  for (const auto& p : d.processes) {
    // A component's role is its component; any other program gets status and heartbeat only.
    ids.push_back({p.name, p.component.empty() ? "other" : p.component, p.vendor});
  }
  for (const auto& m : a.all("--monitor")) {
    const auto colon = m.find(':');
    security::Identity id{m.substr(0, colon), "monitor",
                          colon == std::string::npos ? "" : m.substr(colon + 1)};
    if (id.vendor != "" && id.vendor != "fastdds" && id.vendor != "cyclonedds")
      throw component::UsageError("--monitor: unknown vendor '" + id.vendor + "' in '" + m +
                                  "' (available: fastdds, cyclonedds)");
    ids.push_back(std::move(id));
  }
  security::InitOptions o;
  o.deployment = d.name;
  if (auto days = a.uint("--days", 36500)) {
    if (*days == 0) throw component::UsageError("--days: must be at least 1");
    o.days = static_cast<int>(*days);
    o.ca_days = std::max(o.ca_days, o.days);
  }
  o.new_ca = a.has("--new-ca");
  const auto r = security::init(dir, ids, o);  // a SecurityError names the file: exit 1
  if (!a.has("--quiet")) {
    out << (r.created_ca ? "created CA " : "reused CA ") << (dir / "ca" / "ca_cert.pem").string()
        << "\n";
    for (const auto& id : ids)
      out << "identity " << id.name << " (" << id.role
          << (id.vendor.empty() ? "" : ", " + id.vendor)
          << "): " << (dir / "identities" / id.name).string() << "\n";
    for (const auto& n : r.removed) out << "removed identity " << n << " (not in the deployment)\n";
  }
  return 0;
}

}  // namespace fbsched::cli
