// SPDX-License-Identifier: Apache-2.0
#pragma once
// DDS Security material for a deployment (docs/security.md): a CA, one identity
// (certificate, key, signed permissions) per component, and the signed
// governance document. The roles decide who may write which topic:
//   scheduler -> period commands; executor -> reports, lockstep streams, traces
//   and run control (time_control); plant -> plant outputs and traces;
//   everyone -> its own status and heartbeat; monitor -> nothing.
// Every member may read every fbsched topic.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fbsched::security {

/// A failure to create or read the material; the message names the file.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One participant's identity.
struct Identity {
  /// Process name (a word: letters, digits, '_', '-', '.'); the certificate's CN
  /// and the directory name under identities/.
  std::string name;
  /// plant, executor, scheduler, logger, monitor, or any other component name
  /// (which may write only its status and heartbeat).
  std::string role;
  /// The DDS vendor the identity runs on (fastdds, cyclonedds), or empty for
  /// either. In a mixed deployment the certificates are chosen so that every
  /// Cyclone participant starts the handshake with every Fast DDS one
  /// (docs/security.md, "Mixed vendors").
  std::string vendor;
};

struct InitOptions {
  /// The deployment's name: the certificates' OU.
  std::string deployment = "fbsched";
  /// Validity of the identity certificates and of the permissions grants [days].
  int days = 365;
  /// Validity of a new CA [days].
  int ca_days = 3650;
  /// Replace an existing CA (otherwise it is reused: rotating identities keeps the CA).
  bool new_ca = false;
};

struct InitResult {
  bool created_ca = false;              ///< false: the existing CA was reused
  std::vector<std::string> identities;  ///< the identities written, in order
  std::vector<std::string> removed;     ///< identity directories of names no longer listed
};

/// Writes DIR/ca/{ca_cert.pem, ca_key.pem}, DIR/governance.xml and, per
/// identity, DIR/identities/NAME/{identity_ca.pem, permissions_ca.pem,
/// cert.pem, key.pem, governance.p7s, permissions.xml, permissions.p7s}.
/// Keys are written mode 0600. Re-running it renews every identity (new keys
/// and certificates, re-signed documents) and keeps the CA unless new_ca.
/// Throws SecurityError.
InitResult init(const std::filesystem::path& dir, const std::vector<Identity>& ids,
                const InitOptions& options = {});

/// The highest domain id the documents cover (Cyclone DDS 0.10 parses no higher).
inline constexpr int kMaxSecureDomain = 230;

/// The topics a role may publish.
[[nodiscard]] std::vector<std::string_view> writable_topics(std::string_view role);

/// The governance document (unsigned): every fbsched topic needs
/// authentication, access control and encryption.
[[nodiscard]] std::string governance_xml();

/// The permissions document (unsigned) of one identity.
/// `subject` is the certificate's subject in RFC 2253 form; the times are
/// "YYYY-MM-DDTHH:MM:SS" (UTC).
[[nodiscard]] std::string permissions_xml(const std::string& subject, std::string_view role,
                                          const std::string& not_before,
                                          const std::string& not_after);

/// The roles that have write rights of their own.
[[nodiscard]] const std::vector<std::string>& known_roles();

}  // namespace fbsched::security
