// SPDX-License-Identifier: Apache-2.0
#pragma once
// DDS Security (the OMG builtin plugins: PKI-DH authentication, permissions
// access control, AES-GCM-GMAC cryptography) for both backends, from one
// identity directory that `fbsched security init` writes (docs/security.md).
// FBSCHED_DDS_SECURITY names the directory; unset or empty, security is off.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fbsched::transport::detail {

/// The environment variable that names a participant's identity directory.
inline constexpr const char* kSecurityEnv = "FBSCHED_DDS_SECURITY";

/// The files of one identity, as `file://` URIs (absolute paths).
struct SecurityFiles {
  std::string dir;             ///< the identity directory, absolute
  std::string identity_ca;     ///< identity_ca.pem: the CA that signs identity certificates
  std::string certificate;     ///< cert.pem: this participant's identity certificate
  std::string private_key;     ///< key.pem: its private key
  std::string permissions_ca;  ///< permissions_ca.pem: the CA that signs the two documents
  std::string governance;      ///< governance.p7s: the domain's rules, signed (S/MIME)
  std::string permissions;     ///< permissions.p7s: this identity's grant, signed (S/MIME)
};

using Properties = std::vector<std::pair<std::string, std::string>>;

/// The identity named by FBSCHED_DDS_SECURITY, or nullopt when it is unset or
/// empty. Throws TransportError naming the variable and the first missing file.
[[nodiscard]] std::optional<SecurityFiles> security_files();

/// Participant properties that enable the builtin plugins on Fast DDS 2.x.
[[nodiscard]] Properties fastdds_security_properties(const SecurityFiles& f);

/// Participant QoS properties that enable the builtin plugins on Cyclone DDS;
/// `plugin_dir` holds libdds_security_{auth,ac,crypto}.so (empty: found on the
/// library path by name).
[[nodiscard]] Properties cyclonedds_security_properties(const SecurityFiles& f,
                                                        const std::string& plugin_dir);

}  // namespace fbsched::transport::detail
