#include "glassfuse/security/keystore.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <ctime>
#include <filesystem>

namespace glassfuse::security {

namespace fs = std::filesystem;

namespace {

struct Ca {
  Certificate cert;
  PrivateKey key;
};

std::string path_in(const std::string& dir, const std::string& relative) { return (fs::path(dir) / relative).string(); }

Ca read_ca(const std::string& keystore, const std::string& which) {
  return {Certificate::read_pem(path_in(keystore, "public/" + which + ".cert.pem")),
          PrivateKey::read_pem(path_in(keystore, "private/" + which + ".key.pem"))};
}

void make_dir(const fs::path& dir, fs::perms perms) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw SecurityError(dir.string() + ": cannot be created (" + ec.message() + ")");
  fs::permissions(dir, perms, ec);
}

// The role glassfuse wrote into a permissions.xml ("<!-- glassfuse role: ground -->").
std::string role_in(const std::string& permissions_xml) {
  const std::string marker = "<!-- glassfuse role: ";
  const auto at = permissions_xml.find(marker);
  if (at == std::string::npos) return "";
  const auto from = at + marker.size();
  const auto end = permissions_xml.find_first_of(" ;", from);
  return permissions_xml.substr(from, end == std::string::npos ? std::string::npos : end - from);
}

}  // namespace

std::string normalized_enclave_name(const std::string& name) {
  std::string out;
  std::string token;
  auto flush = [&] {
    if (token.empty()) return;
    if (std::isdigit(static_cast<unsigned char>(token[0]))) {
      throw SecurityError("enclave name '" + name + "': a token starts with a digit");
    }
    out += "/" + token;
    token.clear();
  };
  for (char c : name) {
    if (c == '/') {
      flush();
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      token += c;
    } else {
      throw SecurityError("enclave name '" + name + "': character '" + std::string(1, c) + "' (use [A-Za-z0-9_/])");
    }
  }
  flush();
  return out.empty() ? "/" : out;
}

EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave) {
  const std::string name = normalized_enclave_name(enclave);
  const fs::path dir = fs::path(keystore) / "enclaves" / name.substr(1);
  auto file = [&dir](const char* f) { return (dir / f).string(); };
  return {file("identity_ca.cert.pem"), file("cert.pem"),       file("key.pem"),
          file("permissions_ca.cert.pem"), file("governance.p7s"), file("permissions.p7s")};
}

void create_keystore(const std::string& dir, const KeystoreOptions& options) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
    throw SecurityError(dir + ": exists and is not an empty folder (a keystore is never overwritten)");
  }
  make_dir(fs::path(dir) / "public", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                         fs::perms::others_read | fs::perms::others_exec);
  make_dir(fs::path(dir) / "private", fs::perms::owner_all);
  make_dir(fs::path(dir) / "enclaves", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                           fs::perms::others_read | fs::perms::others_exec);
  // Two CAs, as the DDS-Security spec separates them: who you are, and what you may do.
  const PrivateKey identity_key = PrivateKey::generate();
  const Certificate identity = Certificate::self_signed_ca("glassfuse identity CA", identity_key, options.ca_validity);
  const PrivateKey permissions_key = PrivateKey::generate();
  const Certificate permissions =
      Certificate::self_signed_ca("glassfuse permissions CA", permissions_key, options.ca_validity);
  write_file(path_in(dir, "private/identity_ca.key.pem"), identity_key.pem(), true);
  write_file(path_in(dir, "private/permissions_ca.key.pem"), permissions_key.pem(), true);
  write_file(path_in(dir, "public/identity_ca.cert.pem"), identity.pem(), false);
  write_file(path_in(dir, "public/permissions_ca.cert.pem"), permissions.pem(), false);
  const std::string governance = governance_xml();
  write_file(path_in(dir, "enclaves/governance.xml"), governance, false);
  write_file(path_in(dir, "enclaves/governance.p7s"), smime_sign(governance, permissions, permissions_key), false);
}

void create_enclave(const std::string& keystore, const std::string& enclave, const EnclaveOptions& options) {
  const std::string name = normalized_enclave_name(enclave);
  if (name == "/") throw SecurityError("enclave name '" + enclave + "': give a name (e.g. /drone1/onboard)");
  const Ca identity = read_ca(keystore, "identity_ca");
  const Ca permissions = read_ca(keystore, "permissions_ca");
  const std::string governance_p7s = read_file(path_in(keystore, "enclaves/governance.p7s"));
  const EnclaveFiles files = enclave_files(keystore, name);
  const fs::path dir = fs::path(files.certificate).parent_path();
  std::error_code ec;
  if (fs::exists(files.certificate, ec) && !options.replace) {
    throw SecurityError(dir.string() + ": enclave " + name + " exists (--replace makes it a new key and certificate)");
  }
  make_dir(dir, fs::perms::owner_all);
  const PrivateKey key = PrivateKey::generate();
  const Certificate cert = Certificate::issue(name, key, identity.cert, identity.key, options.validity);
  const std::string grant = permissions_xml(cert.subject(), options.role, options.node_namespace,
                                            cert.not_before_unix(), cert.not_after_unix());
  const std::string permissions_xml_path = (dir / "permissions.xml").string();
  const bool r = options.replace;
  write_file(files.private_key, key.pem(), true, r);
  write_file(files.certificate, cert.pem(), false, r);
  write_file(files.identity_ca, identity.cert.pem(), false, r);
  write_file(files.permissions_ca, permissions.cert.pem(), false, r);
  write_file(files.governance, governance_p7s, false, r);
  write_file(permissions_xml_path, grant, false, r);
  write_file(files.permissions, smime_sign(grant, permissions.cert, permissions.key), false, r);
}

std::vector<EnclaveInfo> list_enclaves(const std::string& keystore) {
  const fs::path root = fs::path(keystore) / "enclaves";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw SecurityError(root.string() + ": no such folder (not a keystore)");
  std::vector<EnclaveInfo> out;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file() || it->path().filename() != "cert.pem") continue;
    EnclaveInfo info;
    info.name = "/" + fs::relative(it->path().parent_path(), root).generic_string();
    try {
      const Certificate cert = Certificate::read_pem(it->path().string());
      info.subject = cert.subject();
      info.not_after_unix = cert.not_after_unix();
      const fs::path xml = it->path().parent_path() / "permissions.xml";
      if (fs::exists(xml)) info.role = role_in(read_file(xml.string()));
    } catch (const SecurityError& e) {
      info.subject = std::string("(unreadable: ") + e.what() + ")";
    }
    out.push_back(info);
  }
  std::sort(out.begin(), out.end(), [](const EnclaveInfo& a, const EnclaveInfo& b) { return a.name < b.name; });
  return out;
}

std::string check_enclave(const EnclaveFiles& f) {
  try {
    for (const std::string* path : {&f.identity_ca, &f.certificate, &f.private_key, &f.permissions_ca, &f.governance,
                                    &f.permissions}) {
      std::error_code ec;
      if (!fs::is_regular_file(*path, ec)) return *path + ": missing";
    }
    const Certificate identity_ca = Certificate::read_pem(f.identity_ca);
    const Certificate cert = Certificate::read_pem(f.certificate);
    const std::string why = cert.verify_against(identity_ca);
    if (!why.empty()) return f.certificate + ": " + why + " (against " + f.identity_ca + ")";
    if (!cert.matches(PrivateKey::read_pem(f.private_key))) return f.private_key + ": not the key of " + f.certificate;
    const Certificate permissions_ca = Certificate::read_pem(f.permissions_ca);
    smime_verify(f.governance, permissions_ca);
    const std::string grant = smime_verify(f.permissions, permissions_ca);
    if (grant.find("<subject_name>" + cert.subject() + "</subject_name>") == std::string::npos) {
      return f.permissions + ": grants nothing to " + cert.subject() + " (the subject of " + f.certificate + ")";
    }
  } catch (const SecurityError& e) {
    return e.what();
  }
  return "";
}

}  // namespace glassfuse::security
