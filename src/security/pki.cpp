#include "glassfuse/security/pki.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

namespace glassfuse::security {

namespace {

// The newest OpenSSL error as text (the queue is emptied: later calls start clean).
std::string openssl_error() {
  std::string text;
  while (const unsigned long code = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(code, buffer, sizeof buffer);
    text = buffer;
  }
  return text.empty() ? "unknown OpenSSL error" : text;
}

[[noreturn]] void fail(const std::string& what) { throw SecurityError(what + ": " + openssl_error()); }

EVP_PKEY* key_of(const PrivateKey& key) { return static_cast<EVP_PKEY*>(key.handle()); }
X509* cert_of(const Certificate& cert) { return static_cast<X509*>(cert.handle()); }

using Bio = std::unique_ptr<BIO, decltype(&BIO_free)>;
Bio memory_bio() { return Bio(BIO_new(BIO_s_mem()), &BIO_free); }
Bio memory_bio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), &BIO_free);
}
std::string text_of(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<size_t>(size));
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr || X509_add_ext(cert, ext, -1) != 1) fail(std::string("certificate extension ") + value);
  X509_EXTENSION_free(ext);
}

// Serial numbers: 128 random bits, as RFC 5280 recommends (no two certificates of a CA alike).
void random_serial(X509* cert) {
  BIGNUM* bn = BN_new();
  if (bn == nullptr || BN_rand(bn, 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) != 1 ||
      BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert)) == nullptr) {
    BN_free(bn);
    fail("certificate serial number");
  }
  BN_free(bn);
}

X509* build(const std::string& common_name, const PrivateKey& subject_key, X509* issuer, const PrivateKey& issuer_key,
            const Validity& validity, bool is_ca) {
  X509* cert = X509_new();
  if (cert == nullptr) fail("X509_new");
  X509_set_version(cert, 2);  // v3
  random_serial(cert);
  X509_gmtime_adj(X509_getm_notBefore(cert), static_cast<long>(validity.not_before_s));
  X509_gmtime_adj(X509_getm_notAfter(cert), static_cast<long>(validity.not_after_s));
  X509_set_pubkey(cert, key_of(subject_key));
  X509_NAME* name = X509_get_subject_name(cert);
  if (X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(common_name.c_str()),
                                 -1, -1, 0) != 1) {
    X509_free(cert);
    fail("subject CN=" + common_name);
  }
  X509_set_issuer_name(cert, issuer != nullptr ? X509_get_subject_name(issuer) : name);
  X509* signer = issuer != nullptr ? issuer : cert;
  add_extension(cert, signer, NID_basic_constraints, is_ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  // digitalSignature on the CAs too: the permissions CA signs the S/MIME documents itself, and
  // S/MIME verification checks the signer's key usage.
  add_extension(cert, signer, NID_key_usage, is_ca ? "critical,digitalSignature,keyCertSign,cRLSign" : "critical,digitalSignature");
  add_extension(cert, signer, NID_subject_key_identifier, "hash");
  // Names the issuer's key, not only its name: every keystore's CA is "CN=glassfuse identity CA".
  if (issuer != nullptr) add_extension(cert, signer, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(cert, key_of(issuer_key), EVP_sha256()) == 0) {
    X509_free(cert);
    fail("signing the certificate of CN=" + common_name);
  }
  return cert;
}

int64_t unix_time_of(const ASN1_TIME* time) {
  struct tm tm {};
  if (ASN1_TIME_to_tm(time, &tm) != 1) return 0;
  return static_cast<int64_t>(timegm(&tm));
}

}  // namespace

PrivateKey PrivateKey::adopt(void* evp_pkey) {
  PrivateKey key;
  key.key_ = std::shared_ptr<void>(evp_pkey, [](void* p) { EVP_PKEY_free(static_cast<EVP_PKEY*>(p)); });
  return key;
}

PrivateKey PrivateKey::generate() {
  EVP_PKEY* raw = EVP_EC_gen("P-256");
  if (raw == nullptr) fail("generating an EC P-256 key");
  return adopt(raw);
}

PrivateKey PrivateKey::read_pem(const std::string& path) {
  const std::string text = read_file(path);
  Bio bio = memory_bio(text);
  EVP_PKEY* raw = PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr);
  if (raw == nullptr) fail(path + ": not a PEM private key");
  return adopt(raw);
}

std::string PrivateKey::pem() const {
  Bio bio = memory_bio();
  if (PEM_write_bio_PrivateKey(bio.get(), key_of(*this), nullptr, nullptr, 0, nullptr, nullptr) != 1) fail("PEM key");
  return text_of(bio.get());
}

Certificate Certificate::adopt(void* x509) {
  Certificate cert;
  cert.cert_ = std::shared_ptr<void>(x509, [](void* p) { X509_free(static_cast<X509*>(p)); });
  return cert;
}

Certificate Certificate::read_pem(const std::string& path) {
  const std::string text = read_file(path);
  Bio bio = memory_bio(text);
  X509* raw = PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr);
  if (raw == nullptr) fail(path + ": not a PEM certificate");
  return adopt(raw);
}

Certificate Certificate::self_signed_ca(const std::string& common_name, const PrivateKey& key, const Validity& validity) {
  return adopt(build(common_name, key, nullptr, key, validity, true));
}

Certificate Certificate::issue(const std::string& common_name, const PrivateKey& subject_key, const Certificate& issuer,
                               const PrivateKey& issuer_key, const Validity& validity) {
  return adopt(build(common_name, subject_key, cert_of(issuer), issuer_key, validity, false));
}

std::string Certificate::pem() const {
  Bio bio = memory_bio();
  if (PEM_write_bio_X509(bio.get(), cert_of(*this)) != 1) fail("PEM certificate");
  return text_of(bio.get());
}

std::string Certificate::subject() const {
  Bio bio = memory_bio();
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert_of(*this)), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return text_of(bio.get());
}

int64_t Certificate::not_after_unix() const { return unix_time_of(X509_get0_notAfter(cert_of(*this))); }
int64_t Certificate::not_before_unix() const { return unix_time_of(X509_get0_notBefore(cert_of(*this))); }

bool Certificate::matches(const PrivateKey& key) const {
  const bool ok = X509_check_private_key(cert_of(*this), key_of(key)) == 1;
  ERR_clear_error();
  return ok;
}

std::string Certificate::verify_against(const Certificate& ca) const {
  X509_STORE* store = X509_STORE_new();
  X509_STORE_CTX* ctx = X509_STORE_CTX_new();
  std::string why;
  if (store == nullptr || ctx == nullptr || X509_STORE_add_cert(store, cert_of(ca)) != 1 ||
      X509_STORE_CTX_init(ctx, store, cert_of(*this), nullptr) != 1) {
    why = "cannot set up the verification: " + openssl_error();
  } else if (X509_verify_cert(ctx) != 1) {
    why = X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx));
  }
  X509_STORE_CTX_free(ctx);
  X509_STORE_free(store);
  ERR_clear_error();
  return why;
}

std::string smime_sign(const std::string& document, const Certificate& signer, const PrivateKey& key) {
  Bio in = memory_bio(document);
  // Text mode and detached, as `openssl smime -sign -text` and SROS2 sign: Fast DDS verifies with PKCS7_TEXT.
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  PKCS7* p7 = PKCS7_sign(cert_of(signer), key_of(key), nullptr, in.get(), flags);
  if (p7 == nullptr) fail("S/MIME signing");
  Bio out = memory_bio();
  const int written = SMIME_write_PKCS7(out.get(), p7, in.get(), flags);
  PKCS7_free(p7);
  if (written != 1) fail("S/MIME output");
  return text_of(out.get());
}

std::string smime_verify(const std::string& path, const Certificate& ca) {
  const std::string text = read_file(path);
  Bio in = memory_bio(text);
  BIO* content = nullptr;
  PKCS7* p7 = SMIME_read_PKCS7(in.get(), &content);
  if (p7 == nullptr) fail(path + ": not an S/MIME signed document");
  X509_STORE* store = X509_STORE_new();
  X509_STORE_add_cert(store, cert_of(ca));
  Bio out = memory_bio();
  const int ok = PKCS7_verify(p7, nullptr, store, content, out.get(), PKCS7_TEXT);
  PKCS7_free(p7);
  X509_STORE_free(store);
  BIO_free(content);
  if (ok != 1) fail(path + ": its signature does not verify against the permissions CA");
  return text_of(out.get());
}

void write_file(const std::string& path, const std::string& text, bool is_private, bool replace) {
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (replace ? O_TRUNC : O_EXCL);
  const int fd = ::open(path.c_str(), flags, is_private ? 0600 : 0644);
  if (fd < 0) {
    throw SecurityError(path + ": " + (errno == EEXIST ? std::string("already exists (not replaced)") : std::strerror(errno)));
  }
  if (is_private) ::fchmod(fd, 0600);  // a replaced file keeps its old mode otherwise
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw SecurityError(path + ": " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw SecurityError(path + ": " + std::strerror(errno));
}

std::string utc_time(int64_t unix_s, const char* format) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, format, &tm);
  return buffer;
}

std::string read_file(const std::string& path) {
  // Keystore files are a few KiB; anything larger is not one (and is not read whole).
  constexpr std::streamoff kMaxBytes = 1 << 20;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw SecurityError(path + ": cannot be read (" + std::strerror(errno) + ")");
  const std::streamoff size = in.tellg();
  if (size > kMaxBytes) throw SecurityError(path + ": " + std::to_string(size) + " bytes, not a keystore file (at most 1 MiB)");
  in.seekg(0);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace glassfuse::security
