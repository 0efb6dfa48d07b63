// SPDX-License-Identifier: Apache-2.0
// The CA, the identities and the S/MIME signatures, with libcrypto (OpenSSL 3).
#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <system_error>

#include "fbsched/security/security.hpp"

namespace fbsched::security {
namespace {

namespace fs = std::filesystem;

struct Free {
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(X509_NAME* p) const { X509_NAME_free(p); }
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_EXTENSION* p) const { X509_EXTENSION_free(p); }
  void operator()(BIGNUM* p) const { BN_free(p); }
};
template <typename T>
using Ptr = std::unique_ptr<T, Free>;

[[noreturn]] void fail(const std::string& what) {
  std::string detail;
  if (const unsigned long e = ERR_get_error(); e != 0) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    detail = std::string(": ") + buf;
  }
  ERR_clear_error();
  throw SecurityError(what + detail);
}

std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// Writes a file atomically (a temporary, then rename) with the given mode.
void write_file(const fs::path& p, const std::string& text, mode_t mode = 0644) {
  const fs::path tmp = p.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, mode);
  if (fd < 0) throw SecurityError(tmp.string() + ": cannot write: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw SecurityError(tmp.string() + ": cannot write: " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, mode) != 0 || ::close(fd) != 0)
    throw SecurityError(tmp.string() + ": cannot write: " + std::strerror(errno));
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) throw SecurityError(p.string() + ": cannot write: " + ec.message());
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw SecurityError(p.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Ptr<EVP_PKEY> new_key() {
  // ECDSA P-256: Cyclone then agrees keys with ECDH, which Fast DDS 2.9 also
  // speaks (with RSA keys Cyclone picks DH+MODP, whose encoding the two differ on).
  Ptr<EVP_PKEY> k(EVP_EC_gen("prime256v1"));
  if (!k) fail("cannot generate an EC P-256 key");
  return k;
}

std::string key_pem(EVP_PKEY* k) {
  Ptr<BIO> b(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr))
    fail("cannot encode a private key");
  return bio_text(b.get());
}

std::string cert_pem(X509* c) {
  Ptr<BIO> b(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_X509(b.get(), c)) fail("cannot encode a certificate");
  return bio_text(b.get());
}

Ptr<X509> read_cert(const fs::path& p) {
  const std::string text = read_file(p);
  Ptr<BIO> b(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Ptr<X509> c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) fail(p.string() + ": not a PEM certificate");
  return c;
}

Ptr<EVP_PKEY> read_key(const fs::path& p) {
  const std::string text = read_file(p);
  Ptr<BIO> b(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Ptr<EVP_PKEY> k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!k) fail(p.string() + ": not a PEM private key");
  return k;
}

void add_entry(X509_NAME* n, const char* field, const std::string& value) {
  if (!X509_NAME_add_entry_by_txt(n, field, MBSTRING_UTF8,
                                  reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1, 0))
    fail(std::string("cannot set the certificate's ") + field + " to '" + value + "'");
}

Ptr<X509_NAME> make_name(const std::string& deployment, const std::string& cn, int tweak) {
  Ptr<X509_NAME> n(X509_NAME_new());
  add_entry(n.get(), "O", "fbsched");
  add_entry(n.get(), "OU", deployment);
  add_entry(n.get(), "CN", cn);
  if (tweak > 0) add_entry(n.get(), "serialNumber", "k" + std::to_string(tweak));
  return n;
}

// First byte of SHA-256 over the DER subject: both vendors derive the
// participant's GUID prefix from it (DDS Security 9.3.3), and the participant
// with the smaller GUID starts the handshake.
unsigned char subject_hash_byte(X509_NAME* n) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (!X509_NAME_digest(n, EVP_sha256(), md, &len) || len == 0) fail("cannot hash a subject");
  return md[0];
}

std::string rfc2253(X509_NAME* n) {
  Ptr<BIO> b(BIO_new(BIO_s_mem()));
  if (X509_NAME_print_ex(b.get(), n, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB) < 0)
    fail("cannot print a subject");
  return bio_text(b.get());
}

void add_ext(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  Ptr<X509_EXTENSION> e(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value));
  if (!e || !X509_add_ext(cert, e.get(), -1)) fail(std::string("cannot add extension ") + value);
}

// A certificate for `key` named `subject`, signed by issuer/issuer_key (self-signed when null).
Ptr<X509> make_cert(EVP_PKEY* key, X509_NAME* subject, X509* issuer, EVP_PKEY* issuer_key, int days,
                    bool ca) {
  Ptr<X509> c(X509_new());
  if (!c) fail("cannot allocate a certificate");
  X509_set_version(c.get(), 2);
  Ptr<BIGNUM> serial(BN_new());
  if (!serial || !BN_rand(serial.get(), 63, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) ||
      !BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(c.get())))
    fail("cannot set a serial number");
  // Valid from an hour ago, so that hosts whose clocks differ a little agree.
  X509_gmtime_adj(X509_getm_notBefore(c.get()), -3600);
  X509_gmtime_adj(X509_getm_notAfter(c.get()), static_cast<long>(days) * 86400L);
  X509_set_subject_name(c.get(), subject);
  X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : subject);
  X509_set_pubkey(c.get(), key);
  X509* iss = issuer ? issuer : c.get();
  if (ca) {
    add_ext(c.get(), iss, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature: the CA also signs the governance and permissions (S/MIME).
    add_ext(c.get(), iss, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_ext(c.get(), iss, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(c.get(), iss, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_ext(c.get(), iss, NID_subject_key_identifier, "hash");
  if (!X509_sign(c.get(), issuer_key ? issuer_key : key, EVP_sha256()))
    fail("cannot sign a certificate");
  return c;
}

// S/MIME, detached, text/plain: as `openssl smime -sign -text`, which both
// vendors verify with PKCS7_verify(..., PKCS7_TEXT).
std::string smime_sign(const std::string& text, X509* signer, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Ptr<BIO> in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Ptr<PKCS7> p7(PKCS7_sign(signer, key, nullptr, in.get(), flags));
  if (!p7) fail("cannot sign a document (S/MIME)");
  Ptr<BIO> out(BIO_new(BIO_s_mem()));
  if (!SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags))
    fail("cannot write a signed document (S/MIME)");
  return bio_text(out.get());
}

std::string iso_time(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

bool is_word(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_' || c == '-' || c == '.';
  });
}

void make_dir(const fs::path& p, fs::perms perms) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw SecurityError(p.string() + ": cannot create the directory: " + ec.message());
  fs::permissions(p, perms, ec);
}

}  // namespace

InitResult init(const fs::path& dir, const std::vector<Identity>& ids, const InitOptions& options) {
  if (ids.empty()) throw SecurityError("no identities to create");
  if (!is_word(options.deployment))
    throw SecurityError("'" + options.deployment + "' is not a valid deployment name");
  if (options.days < 1 || options.ca_days < options.days)
    throw SecurityError("validity: need 1 <= days <= ca_days");
  std::set<std::string> names;
  for (const auto& id : ids) {
    if (!is_word(id.name))
      throw SecurityError("'" + id.name +
                          "' is not a valid identity name (letters, digits, '_', '-', '.')");
    if (!names.insert(id.name).second)
      throw SecurityError("identity '" + id.name + "' given twice");
    if (!id.vendor.empty() && id.vendor != "fastdds" && id.vendor != "cyclonedds")
      throw SecurityError("identity '" + id.name + "': unknown vendor '" + id.vendor + "'");
  }

  InitResult result;
  make_dir(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                    fs::perms::others_read | fs::perms::others_exec);
  const fs::path ca_dir = dir / "ca";
  make_dir(ca_dir, fs::perms::owner_all);
  const fs::path ca_cert_file = ca_dir / "ca_cert.pem", ca_key_file = ca_dir / "ca_key.pem";
  Ptr<X509> ca;
  Ptr<EVP_PKEY> ca_key;
  std::error_code ec;
  if (!options.new_ca && fs::exists(ca_cert_file, ec) && fs::exists(ca_key_file, ec)) {
    ca = read_cert(ca_cert_file);
    ca_key = read_key(ca_key_file);
    if (X509_check_private_key(ca.get(), ca_key.get()) != 1)
      fail(ca_key_file.string() + " is not the key of " + ca_cert_file.string());
  } else {
    ca_key = new_key();
    auto name = make_name(options.deployment, "fbsched CA " + options.deployment, 0);
    ca = make_cert(ca_key.get(), name.get(), nullptr, nullptr, options.ca_days, true);
    write_file(ca_key_file, key_pem(ca_key.get()), 0600);
    write_file(ca_cert_file, cert_pem(ca.get()));
    result.created_ca = true;
  }
  const std::string ca_text = cert_pem(ca.get());
  const std::string governance = governance_xml();
  write_file(dir / "governance.xml", governance);
  const std::string governance_p7s = smime_sign(governance, ca.get(), ca_key.get());

  const std::time_t now = std::time(nullptr);
  const std::string not_before = iso_time(now - 3600);
  const std::string not_after = iso_time(now + static_cast<std::time_t>(options.days) * 86400);
  const fs::path id_root = dir / "identities";
  make_dir(id_root, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                        fs::perms::others_read | fs::perms::others_exec);
  for (const auto& id : ids) {
    // In a mixed deployment every Cyclone participant must start the handshake
    // with every Fast DDS one (Fast DDS 2.9 always offers DH+MODP, whose public
    // key Cyclone 0.10 cannot decode; Cyclone offers ECDH, which Fast DDS takes).
    // The smaller GUID starts it; its first byte is 0x80 | hash[0] >> 1, so a
    // Cyclone subject hashes below 0x80 and a Fast DDS one at or above.
    Ptr<X509_NAME> name;
    for (int tweak = 0;; ++tweak) {
      if (tweak > 256) throw SecurityError("cannot find a subject for '" + id.name + "'");
      name = make_name(options.deployment, id.name, tweak);
      const unsigned char h = subject_hash_byte(name.get());
      if (id.vendor.empty() || (id.vendor == "cyclonedds") == (h < 0x80)) break;
    }
    Ptr<EVP_PKEY> key = new_key();
    Ptr<X509> cert = make_cert(key.get(), name.get(), ca.get(), ca_key.get(), options.days, false);
    const fs::path d = id_root / id.name;
    make_dir(d, fs::perms::owner_all);
    write_file(d / "identity_ca.pem", ca_text);
    write_file(d / "permissions_ca.pem", ca_text);
    write_file(d / "key.pem", key_pem(key.get()), 0600);
    write_file(d / "cert.pem", cert_pem(cert.get()));
    write_file(d / "governance.p7s", governance_p7s);
    const std::string perms = permissions_xml(rfc2253(name.get()), id.role, not_before, not_after);
    write_file(d / "permissions.xml", perms);
    write_file(d / "permissions.p7s", smime_sign(perms, ca.get(), ca_key.get()));
    write_file(d / "role", id.role + "\n");
    result.identities.push_back(id.name);
  }
  // Identities of processes that are no longer listed lose their material: a
  // removed component must not keep a valid identity in the directory.
  for (const auto& entry : fs::directory_iterator(id_root, ec)) {
    const std::string n = entry.path().filename().string();
    if (entry.is_directory() && !names.count(n) && fs::exists(entry.path() / "cert.pem")) {
      fs::remove_all(entry.path(), ec);
      result.removed.push_back(n);
    }
  }
  return result;
}

}  // namespace fbsched::security
