#include "pivot/dds/security.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <stdexcept>

namespace pivot::dds {

namespace fs = std::filesystem;

const char* security_plugin_dir() { return PIVOT_DDS_SECURITY_PLUGIN_DIR; }

namespace {

std::string file_uri(const fs::path& p) { return "file:" + p.string(); }

struct KeystoreFiles {
  fs::path identity_ca, permissions_ca, governance, cert, key, permissions, crl;
};

KeystoreFiles files_of(const SecurityIdentity& id) {
  const fs::path k(id.keystore), me = k / "identities" / id.name;
  return {k / "ca" / "identity_ca.pem",
          k / "ca" / "permissions_ca.pem",
          k / "governance.p7s",
          me / "cert.pem",
          me / "key.pem",
          me / "permissions.p7s",
          k / "ca" / "crl.pem"};
}

}  // namespace

std::optional<SecurityIdentity> security_identity_from_env() {
  const char* name = std::getenv("PIVOT_IDENTITY");
  if (!name || !*name) return std::nullopt;
  const char* keys = std::getenv("PIVOT_KEYS");
  if (!keys || !*keys) throw std::runtime_error(std::string("PIVOT_IDENTITY is '") + name + "' but PIVOT_KEYS (the keystore) is not set");
  SecurityIdentity id{fs::absolute(keys).string(), name};
  if (!fs::is_directory(fs::path(id.keystore) / "identities" / id.name))
    throw std::runtime_error("no identity '" + id.name + "' in the keystore " + id.keystore + " (deploy/pivot keys list)");
  const KeystoreFiles f = files_of(id);
  for (const fs::path& p : {f.identity_ca, f.permissions_ca, f.governance, f.cert, f.key, f.permissions})
    if (!fs::exists(p)) throw std::runtime_error("identity '" + id.name + "': " + p.string() + " is missing");
  return id;
}

bool insecure_allowed() {
  const char* v = std::getenv("PIVOT_INSECURE");
  return v && std::string(v) == "1";
}

std::string no_identity_error(int domain) {
  return "no DDS Security identity: this process would join domain " + std::to_string(domain) +
         " unsecured. Set PIVOT_IDENTITY (and PIVOT_KEYS, default run/keys: deploy/pivot keys init; deploy/pivot and "
         "pivot up set both), or run it with --insecure / PIVOT_INSECURE=1 (docs/security.md)";
}

void set_security_properties(dds_qos_t* qos, const SecurityIdentity& id) {
  const KeystoreFiles f = files_of(id);
  const fs::path dir(security_plugin_dir());
  const auto plugin = [&](const char* prefix, const char* lib, const char* init, const char* fini) {
    dds_qset_prop(qos, (std::string(prefix) + ".library.path").c_str(), (dir / lib).c_str());
    dds_qset_prop(qos, (std::string(prefix) + ".library.init").c_str(), init);
    dds_qset_prop(qos, (std::string(prefix) + ".library.finalize").c_str(), fini);
  };
  plugin("dds.sec.auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication");
  plugin("dds.sec.access", "libdds_security_ac.so", "init_access_control", "finalize_access_control");
  plugin("dds.sec.crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file_uri(f.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file_uri(f.cert).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file_uri(f.key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file_uri(f.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file_uri(f.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file_uri(f.permissions).c_str());
  // The identity CA's revocation list (pivot keys revoke): a revoked certificate, or a copy of
  // one kept by whoever had it, is refused at the handshake and as the local identity.
  if (fs::exists(f.crl)) dds_qset_prop(qos, "org.eclipse.cyclonedds.sec.auth.crl", file_uri(f.crl).c_str());
  // Private keys encrypted with a password (pivot keys init --key-password-file FILE).
  if (const char* pw = std::getenv("PIVOT_KEY_PASSWORD_FILE"); pw && *pw) {
    std::ifstream in(pw);
    std::string password;
    if (!in || !std::getline(in, password)) throw std::runtime_error(std::string("cannot read the key password file ") + pw);
    if (password.size() > 1024) throw std::runtime_error(std::string("the key password in ") + pw + " is longer than 1024 characters");
    dds_qset_prop(qos, "dds.sec.auth.password", password.c_str());
  }
}

}  // namespace pivot::dds
