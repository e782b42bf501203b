#pragma once
// The few X.509 / S/MIME operations a DDS-Security keystore needs, on Debian's OpenSSL 3 (the library
// Fast DDS's security plugins link): EC P-256 keys, CA and identity certificates, S/MIME signing and
// verification of governance and permissions documents. No cryptography of our own.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace glassfuse::security {

// Any failure of the keystore or of its files; the message names the file and what is wrong.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An EC P-256 private key (the curve SROS2 and Fast DDS's PKI-DH use).
class PrivateKey {
 public:
  static PrivateKey generate();
  static PrivateKey read_pem(const std::string& path);  // SecurityError naming the file
  static PrivateKey adopt(void* evp_pkey);               // takes ownership of an EVP_PKEY*
  std::string pem() const;                              // PKCS#8, unencrypted (as SROS2 writes it)
  void* handle() const { return key_.get(); }           // EVP_PKEY*

 private:
  std::shared_ptr<void> key_;
};

// The validity window of a new certificate, in seconds relative to now (negative: in the past).
struct Validity {
  int64_t not_before_s = -60;  // a minute back: clocks of a fleet are not exactly equal
  int64_t not_after_s = 365LL * 24 * 3600;
};

class Certificate {
 public:
  static Certificate read_pem(const std::string& path);  // SecurityError naming the file
  static Certificate adopt(void* x509);                  // takes ownership of an X509*
  // A self-signed CA (basicConstraints CA:TRUE, keyCertSign) with subject "CN=<common_name>".
  static Certificate self_signed_ca(const std::string& common_name, const PrivateKey& key, const Validity& validity);
  // An identity certificate for `subject_key`'s public key, issued by `issuer` with `issuer_key`.
  static Certificate issue(const std::string& common_name, const PrivateKey& subject_key, const Certificate& issuer,
                           const PrivateKey& issuer_key, const Validity& validity);
  std::string pem() const;
  std::string subject() const;     // RFC 2253, as Fast DDS compares it with a grant's subject_name
  int64_t not_after_unix() const;  // seconds since the epoch
  int64_t not_before_unix() const;
  bool matches(const PrivateKey& key) const;  // the key is this certificate's public key's
  // "" if this certificate was issued by `ca` (signature, and validity at the present time), else why not.
  std::string verify_against(const Certificate& ca) const;
  void* handle() const { return cert_.get(); }  // X509*

 private:
  std::shared_ptr<void> cert_;
};

// `document` signed by `signer` as S/MIME (multipart/signed, text mode, detached): the .p7s format
// of DDS-Security governance and permissions files (what `openssl smime -sign -text` writes).
std::string smime_sign(const std::string& document, const Certificate& signer, const PrivateKey& key);
// The signed document of a .p7s file if its signature verifies against `ca`; SecurityError naming
// the file otherwise.
std::string smime_verify(const std::string& path, const Certificate& ca);

// Writes `text` to `path` (mode 0600 for private keys, 0644 otherwise), replacing nothing: a file
// already there is a SecurityError unless `replace`.
void write_file(const std::string& path, const std::string& text, bool is_private, bool replace = false);
std::string read_file(const std::string& path);  // SecurityError naming the file

// A time (seconds since the epoch) in UTC, by strftime's `format`.
std::string utc_time(int64_t unix_s, const char* format);

}  // namespace glassfuse::security
