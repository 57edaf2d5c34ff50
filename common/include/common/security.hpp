// DDS Security for a participant (docs/security.md): authentication by a certificate of the project's CA
// (builtin.PKI-DH), access control by a governance and a permissions document the CA signed
// (builtin.Access-Permissions), encryption and signing (builtin.AES-GCM-GMAC). The files are those
// scripts/make_certs.sh makes in a certificate folder, one identity per process, named after the process.
#pragma once

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace neuroloco::dds {

// The environment variable that hands a process its certificate folder: set (to a folder), the process's
// participant is secured with the identity of its name; unset or empty, it is not secured. The orchestrator sets
// it for the processes it starts (security.enabled, the default), docker/compose.yaml for the containers.
inline const char* kSecurityDirVariable = "NEUROLOCO_SECURITY_DIR";

// The folder $NEUROLOCO_SECURITY_DIR names, or "" when it is unset or empty.
std::string security_dir_from_env();

// The files of one identity in a certificate folder.
struct SecurityFiles {
  std::string identity_ca, certificate, private_key;  // authentication
  std::string permissions_ca, governance, permissions;  // access control
};
SecurityFiles security_files(const std::string& dir, const std::string& identity);

// Checks that every file of `f` exists and can be read; throws std::runtime_error naming the identity, the file
// and what is wrong (and how to make the files) otherwise.
void check_security_files(const SecurityFiles& f, const std::string& identity);

// Adds the security properties of `f` to a participant's QoS (the plugins and their files, as file:// URIs).
void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& f);

// Both: the identity `identity` of the folder `dir`, checked, applied to `qos`.
void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& dir,
                    const std::string& identity);

}  // namespace neuroloco::dds
