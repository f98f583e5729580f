// pronk::services security configuration (security.hpp): rcl's environment semantics, the enclave
// folder, the participant properties, and the artifact checks on keystores made by
// pronk-security (PRONK_SECURITY_TOOL) in a temporary directory.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include "pronk/services/security.hpp"

namespace fs = std::filesystem;
using pronk::services::SecurityOptions;

namespace {

struct Keystores : ::testing::Test {
  static fs::path root;
  static void SetUpTestSuite() {
    // One directory per process: ctest -j runs the tests of this file in parallel processes.
    root = fs::path(::testing::TempDir()) / ("pronk_security_unit_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    for (const char* ks : {"a", "b"}) {
      const std::string cmd = std::string(PRONK_SECURITY_TOOL) + " generate-artifacts -k " +
                              (root / ks).string() + " -e /pronk/learner /pronk/monitor";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root); }
  static std::string enclave(const char* ks, const char* e) {
    return (root / ks / "enclaves" / e).string();
  }
  // A copy of keystore a's learner enclave with `file` replaced by keystore `from`'s `src`.
  static std::string broken(const std::string& name, const std::string& file, const char* from,
                            const char* src_enclave) {
    const fs::path dir = root / "broken" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& f : fs::directory_iterator(enclave("a", "pronk/learner")))
      fs::copy_file(fs::canonical(f.path()), dir / f.path().filename());
    fs::remove(dir / file);
    fs::copy_file(fs::canonical(fs::path(enclave(from, src_enclave)) / file), dir / file);
    return dir.string();
  }
};
fs::path Keystores::root;

std::string thrown(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SecurityOptions, FromEnvironmentIsCaseSensitiveLikeRcl) {
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  setenv("ROS_SECURITY_KEYSTORE", "/ks", 1);
  setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/pronk/x", 1);
  SecurityOptions o = pronk::services::securityOptionsFromEnvironment();
  EXPECT_TRUE(o.enable);
  EXPECT_TRUE(o.enforce);
  EXPECT_EQ(o.keystore, "/ks");
  EXPECT_EQ(o.enclave_override, "/pronk/x");
  setenv("ROS_SECURITY_ENABLE", "True", 1);
  setenv("ROS_SECURITY_STRATEGY", "enforce", 1);
  o = pronk::services::securityOptionsFromEnvironment();
  EXPECT_FALSE(o.enable);
  EXPECT_FALSE(o.enforce);
  for (const char* v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE",
                        "ROS_SECURITY_ENCLAVE_OVERRIDE"})
    unsetenv(v);
  EXPECT_FALSE(pronk::services::securityOptionsFromEnvironment().enable);
}

TEST_F(Keystores, SecureRootUsesOverrideThenNodeEnclave) {
  SecurityOptions o;
  o.keystore = (root / "a").string();
  EXPECT_EQ(pronk::services::secureRoot(o, "/pronk/learner"), enclave("a", "pronk/learner"));
  EXPECT_EQ(pronk::services::secureRoot(o, "/pronk/nobody"), "");
  o.enclave_override = "/pronk/monitor";
  EXPECT_EQ(pronk::services::secureRoot(o, "/pronk/learner"), enclave("a", "pronk/monitor"));
  o.keystore.clear();
  EXPECT_EQ(pronk::services::secureRoot(o, "/pronk/learner"), "");
}

TEST_F(Keystores, PropertiesAreTheRmwFastrtpsOnes) {
  const std::string dir = enclave("a", "pronk/learner");
  std::map<std::string, std::string> p;
  for (const auto& [k, v] : pronk::services::securityProperties(dir)) p[k] = v;
  EXPECT_EQ(p.size(), 9u);
  EXPECT_EQ(p["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(p["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(p["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  const std::string uri = "file://" + dir + "/";
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.identity_ca"], uri + "identity_ca.cert.pem");
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.identity_certificate"], uri + "cert.pem");
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.private_key"], uri + "key.pem");
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.permissions_ca"],
            uri + "permissions_ca.cert.pem");
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.governance"], uri + "governance.p7s");
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.permissions"], uri + "permissions.p7s");
}

TEST_F(Keystores, StrategyDecidesWhatAMissingEnclaveDoes) {
  SecurityOptions o;
  o.keystore = (root / "a").string();
  EXPECT_TRUE(pronk::services::securityPropertiesFor(o, "/pronk/nobody").empty());  // disabled
  o.enable = true;
  EXPECT_TRUE(pronk::services::securityPropertiesFor(o, "/pronk/nobody").empty());  // Permissive
  EXPECT_EQ(pronk::services::securityPropertiesFor(o, "/pronk/learner").size(), 9u);
  o.enforce = true;
  const std::string e = thrown([&] { pronk::services::securityPropertiesFor(o, "/pronk/nobody"); });
  EXPECT_NE(e.find("SECURITY ERROR: unable to find a folder matching the name '/pronk/nobody'"),
            std::string::npos)
      << e;
}

TEST_F(Keystores, ForeignOrMismatchedArtifactsAreNamed) {
  struct Case {
    const char* name;
    const char* file;
    const char* from;
    const char* enclave;
    const char* expect;
  };
  for (const Case& c : {
           Case{"key", "key.pem", "a", "pronk/monitor", "key.pem: does not match cert.pem"},
           Case{"cert", "cert.pem", "b", "pronk/learner", "cert.pem: not signed by identity_ca"},
           Case{"perm", "permissions.p7s", "b", "pronk/learner",
                "permissions.p7s: signature verification against permissions_ca.cert.pem"},
           Case{"gov", "governance.p7s", "b", "pronk/learner",
                "governance.p7s: signature verification"},
       }) {
    const std::string dir = broken(c.name, c.file, c.from, c.enclave);
    const std::string e = thrown([&] { pronk::services::verifyEnclaveArtifacts(dir); });
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.name << ": " << e;
  }
  const std::string dir = broken("missing", "key.pem", "a", "pronk/learner");
  fs::remove(fs::path(dir) / "permissions.p7s");
  EXPECT_NE(thrown([&] {
              pronk::services::verifyEnclaveArtifacts(dir);
            }).find("permissions.p7s: missing"),
            std::string::npos);
  EXPECT_EQ(thrown([&] { pronk::services::verifyEnclaveArtifacts(enclave("a", "pronk/learner")); }),
            "");
}
