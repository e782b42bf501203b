#include "glassfuse/security/security_config.hpp"

#include <cstdlib>

#include "glassfuse/security/keystore.hpp"

namespace glassfuse::security {

namespace {
std::string value_of(const Environment& env, const char* name) {
  const char* v = env(name);
  return v == nullptr ? std::string() : std::string(v);
}
}  // namespace

ResolvedSecurity resolve_security(const SecurityFlags& flags, const Environment& env) {
  const bool asked_by_flag = !flags.keystore.empty() || !flags.enclave.empty();
  const bool enabled = asked_by_flag || value_of(env, "ROS_SECURITY_ENABLE") == "true";  // ROS 2: exactly "true"
  ResolvedSecurity out;
  if (!enabled) return out;
  const std::string strategy = value_of(env, "ROS_SECURITY_STRATEGY");
  const bool enforce = strategy == "Enforce" || (strategy.empty() && asked_by_flag);
  const std::string why_enforced =
      strategy == "Enforce" ? "ROS_SECURITY_STRATEGY=Enforce" : "--keystore/--enclave given, no ROS_SECURITY_STRATEGY";
  const std::string keystore = flags.keystore.empty() ? value_of(env, "ROS_SECURITY_KEYSTORE") : flags.keystore;
  const std::string override_name = value_of(env, "ROS_SECURITY_ENCLAVE_OVERRIDE");
  const std::string enclave = !override_name.empty() ? override_name : flags.enclave.empty() ? "/" : flags.enclave;

  std::string problem;
  if (keystore.empty()) {
    problem = "security is on but no keystore is given (--keystore DIR or ROS_SECURITY_KEYSTORE)";
  } else {
    try {
      out.files = enclave_files(keystore, enclave);
      problem = check_enclave(out.files);
    } catch (const SecurityError& e) {
      problem = e.what();
    }
  }
  if (problem.empty()) {
    out.notice = "security: enclave " + normalized_enclave_name(enclave) + " of keystore " + keystore +
                 (!override_name.empty() && !flags.enclave.empty() && override_name != flags.enclave
                      ? " (ROS_SECURITY_ENCLAVE_OVERRIDE overrides --enclave " + flags.enclave + ")"
                      : std::string());
    return out;
  }
  if (enforce) throw SecurityError(problem + " [" + why_enforced + ": not starting]");
  out.files = {};
  out.notice = "security: " + problem + "; running WITHOUT security (ROS_SECURITY_STRATEGY=" +
               (strategy.empty() ? std::string("unset, Permissive") : strategy) + ")";
  return out;
}

}  // namespace glassfuse::security
