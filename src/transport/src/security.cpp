// SPDX-License-Identifier: Apache-2.0
#include "security.hpp"

#include <cstdlib>
#include <fbsched/transport/error.hpp>
#include <filesystem>
#include <system_error>

namespace fbsched::transport::detail {

std::optional<SecurityFiles> security_files() {
  const char* value = std::getenv(kSecurityEnv);
  if (value == nullptr || *value == '\0') return std::nullopt;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::absolute(value, ec).lexically_normal();
  const std::string where = std::string(kSecurityEnv) + "=" + value;
  if (ec || !fs::is_directory(dir, ec))
    throw TransportError(where + ": no such identity directory (create one with `fbsched " +
                         "security init DIR DEPLOYMENT`, docs/security.md)");
  const auto file = [&](const char* name) {
    const fs::path p = dir / name;
    if (!fs::is_regular_file(p, ec))
      throw TransportError(where + ": " + p.string() +
                           " is missing (an identity directory of `fbsched security init` holds "
                           "identity_ca.pem, cert.pem, key.pem, permissions_ca.pem, "
                           "governance.p7s and permissions.p7s)");
    return "file://" + p.string();  // both vendors accept file://PATH
  };
  SecurityFiles f;
  f.dir = dir.string();
  f.identity_ca = file("identity_ca.pem");
  f.certificate = file("cert.pem");
  f.private_key = file("key.pem");
  f.permissions_ca = file("permissions_ca.pem");
  f.governance = file("governance.p7s");
  f.permissions = file("permissions.p7s");
  return f;
}

Properties fastdds_security_properties(const SecurityFiles& f) {
  // Fast DDS 2.x names each plugin's properties after the plugin.
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", f.identity_ca},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", f.certificate},
      {"dds.sec.auth.builtin.PKI-DH.private_key", f.private_key},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", f.permissions_ca},
      {"dds.sec.access.builtin.Access-Permissions.governance", f.governance},
      {"dds.sec.access.builtin.Access-Permissions.permissions", f.permissions},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

Properties cyclonedds_security_properties(const SecurityFiles& f, const std::string& plugin_dir) {
  // Cyclone uses the specification's generic names, and loads each plugin
  // itself: with any dds.sec.* property in the QoS it requires all of these.
  const auto lib = [&](const char* name) {
    return plugin_dir.empty() ? std::string(name) : plugin_dir + "/lib" + name + ".so";
  };
  return {
      {"dds.sec.auth.library.path", lib("dds_security_auth")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", lib("dds_security_crypto")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", lib("dds_security_ac")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", f.identity_ca},
      {"dds.sec.auth.identity_certificate", f.certificate},
      {"dds.sec.auth.private_key", f.private_key},
      {"dds.sec.access.permissions_ca", f.permissions_ca},
      {"dds.sec.access.governance", f.governance},
      {"dds.sec.access.permissions", f.permissions},
  };
}

}  // namespace fbsched::transport::detail
