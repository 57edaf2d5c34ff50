#include "common/security.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace neuroloco::dds {

namespace fs = std::filesystem;

std::string security_dir_from_env() {
  const char* env = std::getenv(kSecurityDirVariable);
  return env ? std::string(env) : std::string();
}

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  const fs::path d = fs::absolute(dir);
  SecurityFiles f;
  f.identity_ca = (d / "ca.pem").string();
  f.certificate = (d / (identity + ".pem")).string();
  f.private_key = (d / (identity + ".key")).string();
  f.permissions_ca = (d / "ca.pem").string();
  f.governance = (d / "governance.p7s").string();
  f.permissions = (d / ("permissions_" + identity + ".p7s")).string();
  return f;
}

void check_security_files(const SecurityFiles& f, const std::string& identity) {
  for (const std::string* p : {&f.identity_ca, &f.certificate, &f.private_key, &f.permissions_ca, &f.governance,
                               &f.permissions}) {
    std::error_code ec;
    const bool exists = fs::is_regular_file(*p, ec);
    std::ifstream in(*p, std::ios::binary);
    const bool readable = exists && in && in.peek() != std::ifstream::traits_type::eof();
    if (!readable) {
      const std::string why = !exists ? "is missing" : !in ? std::string("cannot be read (") + std::strerror(errno) + ")" : "is empty";
      throw std::runtime_error("DDS Security for " + identity + ": " + *p + " " + why +
                               " (make the certificates with scripts/make_certs.sh DIR and pass DIR in " +
                               kSecurityDirVariable + "; or run with --set security.enabled=false)");
    }
  }
}

void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& f) {
  auto& p = qos.properties().properties();
  auto add = [&](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  add("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  add("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  add("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& dir,
                    const std::string& identity) {
  const SecurityFiles f = security_files(dir, identity);
  check_security_files(f, identity);
  apply_security(qos, f);
}

}  // namespace neuroloco::dds
