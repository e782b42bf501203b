#pragma once
// Which enclave a participant uses, from --keystore / --enclave and ROS 2's variables, with their
// ROS 2 meanings (docs/security.md "Turning it on"):
//   ROS_SECURITY_ENABLE=true           security on (also on when --keystore or --enclave is given)
//   ROS_SECURITY_KEYSTORE=DIR          the keystore unless --keystore names one
//   ROS_SECURITY_ENCLAVE_OVERRIDE=NAME the enclave, overriding --enclave (as it overrides a node's)
//   ROS_SECURITY_STRATEGY=Enforce      a missing or bad file refuses the start, naming the file;
//                        anything else (Permissive, ROS 2's default) runs without security and says so.
//   Our one addition: with --keystore or --enclave given and no strategy set, Enforce (a flag asks
//   for security explicitly; falling back silently would be the wrong surprise).
#include <functional>
#include <string>

#include "glassfuse/dds/transport_options.hpp"

namespace glassfuse::security {

struct SecurityFlags {
  std::string keystore;  // --keystore DIR
  std::string enclave;   // --enclave NAME
};

struct ResolvedSecurity {
  dds::SecurityFiles files;  // empty: no security
  std::string notice;        // what was chosen and why, for stderr ("" when security is off and not asked for)
};

using Environment = std::function<const char*(const char* name)>;  // getenv's shape, replaceable in tests

// Throws SecurityError (naming the missing or bad file) under Enforce.
ResolvedSecurity resolve_security(const SecurityFlags& flags, const Environment& env = ::getenv);

}  // namespace glassfuse::security
