#pragma once
// An SROS2-layout keystore (what `ros2 security create_keystore / create_enclave` makes, so either
// tool's keystore works with the other; docs/security.md "Where we differ from SROS2"):
//   DIR/public/{identity_ca,permissions_ca}.cert.pem     the two CAs' certificates
//   DIR/private/{identity_ca,permissions_ca}.key.pem     their keys (0600; keep them off the drone)
//   DIR/enclaves/governance.{xml,p7s}                    the fleet's governance, signed by the permissions CA
//   DIR/enclaves/<name>/{cert.pem,key.pem,identity_ca.cert.pem,permissions_ca.cert.pem,
//                        governance.p7s,permissions.xml,permissions.p7s}
// An enclave name is a path of [A-Za-z0-9_] tokens ("/drone1/onboard"); its certificate's subject
// is "CN=<name>" with the leading "/".
#include <cstdint>
#include <string>
#include <vector>

#include "glassfuse/dds/transport_options.hpp"
#include "glassfuse/security/pki.hpp"
#include "glassfuse/security/policies.hpp"

namespace glassfuse::security {

// The files a participant needs, by their Fast DDS roles (all in the enclave's folder).
using EnclaveFiles = dds::SecurityFiles;
EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave);

// "/drone1/onboard" from "drone1/onboard/" etc.; SecurityError for a name SROS2 would refuse.
std::string normalized_enclave_name(const std::string& name);

struct KeystoreOptions {
  Validity ca_validity{-60, 10LL * 365 * 24 * 3600};  // the CAs: 10 years, as SROS2's
};
// Creates DIR (absent or empty) with both CAs and the signed governance. SecurityError otherwise.
void create_keystore(const std::string& dir, const KeystoreOptions& options = {});

struct EnclaveOptions {
  Role role = Role::kGround;
  std::string node_namespace;  // empty: the role's topics under any namespace; else this one's only
  Validity validity;           // the identity certificate and the permissions grant
  bool replace = false;        // a new key and certificate for an existing enclave (rotation)
};
// Makes enclaves/<name>/ from the keystore's CAs (their keys must be in private/).
void create_enclave(const std::string& keystore, const std::string& name, const EnclaveOptions& options);

struct EnclaveInfo {
  std::string name;     // "/drone1/onboard"
  std::string subject;  // of cert.pem
  std::string role;     // from permissions.xml ("" if not one glassfuse wrote)
  int64_t not_after_unix = 0;
};
std::vector<EnclaveInfo> list_enclaves(const std::string& keystore);

// "" if the enclave's files are all there and valid now: the certificate issued by its identity CA
// and not expired, the key the certificate's, governance and permissions signed by the permissions
// CA, the grant naming the certificate's subject. Else the first bad file's path and what is wrong.
std::string check_enclave(const EnclaveFiles& files);

}  // namespace glassfuse::security
