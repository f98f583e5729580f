// pronk-security (`pronk security ...`): SROS2-compatible keystore tools (security_keystore.hpp).
// Exit codes: 0 ok, 1 failure, 2 bad arguments (also a bad enclave name).
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "pronk/cli/security_keystore.hpp"
#include "pronk/common/cli.hpp"

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  namespace sec = pronk::cli::security;
  CLI::App app{
      "SROS2-compatible keystore; ROS_DOMAIN_ID sets the governance domains. Underscore "
      "spellings (create_keystore, ...) are accepted as in `ros2 security`.",
      "pronk security"};
  app.require_subcommand(1);
  std::string dir, enclave, policy, governance;
  std::vector<std::string> enclaves, policies;
  const char* kGov = "governance to sign (default: sros2's, everything protected)";
  auto* create_keystore = app.add_subcommand(
      "create-keystore", "CA (identity = permissions) and signed governance.p7s");
  create_keystore->alias("create_keystore");
  create_keystore->add_option("DIR", dir, "keystore root")->required();
  create_keystore->add_option("--governance", governance, kGov);
  auto* create_enclave =
      app.add_subcommand("create-enclave", "key/cert + wildcard permissions of ENCLAVE");
  create_enclave->alias("create_enclave");
  create_enclave->add_option("DIR", dir, "keystore root")->required();
  create_enclave->add_option("ENCLAVE", enclave, "e.g. /pronk/learner")->required();
  auto* create_permission = app.add_subcommand(
      "create-permission", "permissions.xml/.p7s of ENCLAVE from an SROS2 policy");
  create_permission->alias("create_permission");
  create_permission->add_option("DIR", dir, "keystore root")->required();
  create_permission->add_option("ENCLAVE", enclave, "e.g. /pronk/learner")->required();
  create_permission->add_option("POLICY", policy, "POLICY.xml")->required();
  auto* generate = app.add_subcommand(
      "generate-artifacts",
      "keystore (if missing), the enclaves of -e and those every -p policy names");
  generate->alias("generate_artifacts");
  generate->add_option("-k,--keystore-root-path", dir,
                       "keystore root (default: "
                       "ROS_SECURITY_KEYSTORE)");
  generate->add_option("-e,--enclaves", enclaves, "enclaves to create");
  generate->add_option("-p,--policy-files", policies, "SROS2 policy files");
  generate->add_option("--governance", governance, kGov);
  auto* list = app.add_subcommand("list-enclaves", "the enclaves of the keystore");
  list->alias("list_enclaves");
  list->add_option("DIR", dir, "keystore root")->required();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  const CLI::App* verb = app.get_subcommands().front();
  try {
    if (verb == generate && dir.empty()) {
      const char* k = std::getenv("ROS_SECURITY_KEYSTORE");
      if (k == nullptr || *k == '\0') throw cli::UsageError("-k DIR (or ROS_SECURITY_KEYSTORE)");
      dir = k;
    }
    // A bad enclave name is a usage error, whatever state the keystore is in.
    if (!enclave.empty()) sec::validateEnclave(enclave);
    for (const auto& e : enclaves) sec::validateEnclave(e);
    const sec::Keystore ks{dir};
    if (verb == create_keystore) {
      sec::createKeystore(ks, governance);
    } else if (verb == create_enclave) {
      sec::createEnclave(ks, enclave);
    } else if (verb == create_permission) {
      sec::createPermission(ks, enclave, policy);
    } else if (verb == list) {
      for (const auto& e : sec::listEnclaves(ks)) std::printf("%s\n", e.c_str());
    } else {
      if (!ks.valid()) {
        sec::createKeystore(ks, governance);
      } else if (!governance.empty()) {
        sec::signGovernance(ks, governance);
      }
      for (const auto& e : enclaves) sec::createEnclave(ks, e);
      for (const auto& p : policies) {
        for (const auto& e : sec::policyEnclaves(p)) {
          sec::createEnclave(ks, e);
          sec::createPermission(ks, e, p);
        }
      }
    }
  } catch (const std::invalid_argument& e) {
    return cli::report(app, e.what());
  } catch (const cli::UsageError& e) {
    return cli::report(app, e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk security: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
