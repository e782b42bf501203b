// `glassfuse security create-keystore | create-enclave | list-enclaves | check`: SROS2-layout
// DDS-Security keystores (docs/security.md), in the spirit of `ros2 security`. Exit 0 done, 1 refused
// (the message names the file), 2 usage.
#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "glassfuse/security/keystore.hpp"

namespace glassfuse::cli {
namespace {

std::string date_of(int64_t unix_s) { return security::utc_time(unix_s, "%Y-%m-%d %H:%M UTC"); }

// A refusal: say why on stderr and exit 1 (CLI::RuntimeError carries the code to main).
template <class F>
void refusing(F&& body) {
  try {
    body();
  } catch (const security::SecurityError& e) {
    std::cerr << "glassfuse security: " << e.what() << "\n";
    throw CLI::RuntimeError(1);
  }
}

}  // namespace

void add_security_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("security", "DDS-Security keystores, SROS2 layout (docs/security.md)");
  cmd->require_subcommand(1);

  struct Options {
    std::string dir, name, role = "ground", node_namespace;
    int days = 365;
    bool replace = false;
  };
  auto o = std::make_shared<Options>();

  auto* keystore = cmd->add_subcommand("create-keystore", "Make DIR (absent or empty): identity CA, permissions CA, "
                                                          "signed governance. Keep DIR/private off the drones");
  keystore->add_option("DIR", o->dir, "Keystore folder")->required();
  keystore->callback([o] {
    refusing([&] { security::create_keystore(o->dir); });
    std::cout << "keystore " << o->dir << ": identity and permissions CAs (10 years), governance signed\n";
  });

  auto* enclave = cmd->add_subcommand(
      "create-enclave", "Make DIR/enclaves/NAME/: an identity (EC P-256 key, certificate CN=NAME) and the role's "
                        "permissions signed by the permissions CA; copy that folder to the machine that runs it");
  enclave->add_option("DIR", o->dir, "Keystore folder (glassfuse or ros2 security create-keystore)")->required();
  enclave->add_option("NAME", o->name, "Enclave name, e.g. /drone1/onboard")->required();
  enclave->add_option("--role", o->role,
                      "onboard (node, mapper), sensors (camera, sonar, odometry, replay), ground (echo, record: "
                      "outputs only), operator (ground + param set)")
      ->check(CLI::IsMember({"onboard", "sensors", "ground", "operator"}))
      ->required();
  enclave->add_option("--namespace", o->node_namespace,
                      "Grant the role's topics under this node namespace only (default: any namespace)");
  enclave->add_option("--days", o->days, "Validity of the certificate and the grant, days")
      ->check(CLI::Range(1, 3650))
      ->capture_default_str();
  enclave->add_flag("--replace", o->replace, "Rotate: a new key and certificate for an existing enclave");
  enclave->callback([o] {
    refusing([&] {
      security::EnclaveOptions options;
      options.role = security::parse_role(o->role);
      options.node_namespace = o->node_namespace;
      options.validity.not_after_s = static_cast<int64_t>(o->days) * 24 * 3600;
      options.replace = o->replace;
      security::create_enclave(o->dir, o->name, options);
      const auto files = security::enclave_files(o->dir, o->name);
      std::cout << "enclave " << security::normalized_enclave_name(o->name) << " (" << o->role << ", "
                << o->days << " days): " << files.certificate.substr(0, files.certificate.size() - 9) << "\n";
    });
  });

  auto* list = cmd->add_subcommand("list-enclaves", "One line per enclave: name, role, subject, expiry");
  list->add_option("DIR", o->dir, "Keystore folder")->required();
  list->callback([o] {
    refusing([&] {
      const auto now = static_cast<int64_t>(std::time(nullptr));
      for (const auto& e : security::list_enclaves(o->dir)) {
        std::cout << e.name << "  role " << (e.role.empty() ? "?" : e.role) << "  " << e.subject << "  "
                  << (e.not_after_unix < now ? "EXPIRED " : "until ") << date_of(e.not_after_unix) << "\n";
      }
    });
  });

  auto* check = cmd->add_subcommand("check", "Check an enclave's files as a participant would load them");
  check->add_option("DIR", o->dir, "Keystore folder")->required();
  check->add_option("NAME", o->name, "Enclave name")->required();
  check->callback([o] {
    refusing([&] {
      const std::string problem = security::check_enclave(security::enclave_files(o->dir, o->name));
      if (!problem.empty()) throw security::SecurityError(problem);
      std::cout << "enclave " << security::normalized_enclave_name(o->name) << ": ok\n";
    });
  });
}

}  // namespace glassfuse::cli
