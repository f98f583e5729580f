// SROS2-compatible keystore operations behind `pronk security` (layout and signatures as
// `ros2 security`; details at the top of security_keystore.cpp). Every function throws
// std::invalid_argument on a bad name and std::runtime_error on a failed file or OpenSSL step.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pronk::cli::security {

namespace fs = std::filesystem;

struct Keystore {
  fs::path root;
  fs::path pub() const { return root / "public"; }
  fs::path priv() const { return root / "private"; }
  fs::path enclaves() const { return root / "enclaves"; }
  bool valid() const {
    return fs::is_regular_file(pub() / "permissions_ca.cert.pem") &&
           fs::is_regular_file(pub() / "identity_ca.cert.pem") &&
           fs::is_regular_file(priv() / "permissions_ca.key.pem") &&
           fs::is_regular_file(priv() / "identity_ca.key.pem") &&
           fs::is_regular_file(enclaves() / "governance.p7s");
  }
  fs::path enclaveDir(const std::string& enclave) const {
    std::string rel = enclave;
    while (!rel.empty() && rel.front() == '/') rel.erase(0, 1);
    return (enclaves() / rel).lexically_normal();
  }
};

/// CA (identity = permissions) and signed governance (`governance_file`, else sros2's default).
void createKeystore(const Keystore& ks, const std::string& governance_file);
/// Re-signs `governance_file` as the keystore's governance.p7s.
void signGovernance(const Keystore& ks, const std::string& governance_file);
/// rclpy validate_namespace rules; throws std::invalid_argument naming the enclave.
void validateEnclave(const std::string& enclave);
/// Key, certificate and wildcard permissions for `enclave` (an existing key is kept).
void createEnclave(const Keystore& ks, const std::string& enclave);
/// permissions.xml / .p7s of `enclave` from an SROS2 policy file.
void createPermission(const Keystore& ks, const std::string& enclave, const fs::path& policy);
/// The enclave paths a policy file names.
std::vector<std::string> policyEnclaves(const fs::path& policy);
/// The enclaves of a keystore (those with a key.pem), sorted.
std::vector<std::string> listEnclaves(const Keystore& ks);

}  // namespace pronk::cli::security
