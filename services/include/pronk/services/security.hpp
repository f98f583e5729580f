// DDS-Security for the runtime, with the environment and keystore layout of ROS 2 (rcl + rmw):
//   ROS_SECURITY_ENABLE=true        security on (any other value: off)
//   ROS_SECURITY_STRATEGY=Enforce   refuse to start without valid artifacts (else Permissive:
//                                   warn and run unsecured when the enclave is missing)
//   ROS_SECURITY_KEYSTORE=DIR       SROS2 keystore (public/, private/, enclaves/)
//   ROS_SECURITY_ENCLAVE_OVERRIDE   enclave used instead of the node's (ContextOptions::enclave)
// The enclave directory <keystore>/enclaves/<enclave> holds identity_ca.cert.pem, cert.pem,
// key.pem, permissions_ca.cert.pem, governance.p7s, permissions.p7s (crl.pem optional).
// No Fast DDS types here: the context copies the (name, value) pairs into its PropertyPolicy.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pronk::services {

struct SecurityOptions {
  bool enable = false;           //!< ROS_SECURITY_ENABLE == "true"
  bool enforce = false;          //!< ROS_SECURITY_STRATEGY == "Enforce"
  std::string keystore;          //!< ROS_SECURITY_KEYSTORE
  std::string enclave_override;  //!< ROS_SECURITY_ENCLAVE_OVERRIDE
};

/// Reads the four variables above exactly as rcl does (case-sensitive "true" / "Enforce").
SecurityOptions securityOptionsFromEnvironment();

/// rcl_get_secure_root: <keystore>/enclaves/<override or enclave> when that directory exists,
/// else "" (also when the keystore is unset or empty).
std::string secureRoot(const SecurityOptions& options, const std::string& enclave);

/// Checks the artifacts of one enclave directory before Fast DDS sees them, so that a broken
/// keystore fails with a message naming the file: all six files present; cert.pem signed by
/// identity_ca.cert.pem and matching key.pem; governance.p7s and permissions.p7s S/MIME
/// signatures made by permissions_ca.cert.pem over their content. Throws std::runtime_error.
void verifyEnclaveArtifacts(const std::string& enclave_dir);

using PropertyList = std::vector<std::pair<std::string, std::string>>;

/// The DomainParticipant properties rmw_fastrtps sets for an enclave directory (builtin
/// PKI-DH, Access-Permissions, AES-GCM-GMAC; file:// URIs). Verifies the artifacts first.
PropertyList securityProperties(const std::string& enclave_dir);

/// Security properties for a participant of `enclave` under `options`: empty when security is
/// off, or (Permissive) when the enclave directory or one of its files is missing (a warning
/// goes to stderr). Throws std::runtime_error with a "SECURITY ERROR" message when Enforce
/// cannot find the artifacts, and whenever present artifacts fail verifyEnclaveArtifacts.
PropertyList securityPropertiesFor(const SecurityOptions& options, const std::string& enclave);

}  // namespace pronk::services
