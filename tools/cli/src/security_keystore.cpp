// Size (~520 lines): every sros2 step (CA, governance, enclave, permissions) shares the OpenSSL
// and XML helpers of this file.
// The keystore behind `pronk security` (security.cpp parses the flags): SROS2-compatible, laid out
// and signed as `ros2 security` (sros2) does, so the keystore also serves rclpy/rclcpp nodes:
//   DIR/public/ca.cert.pem, identity_ca.cert.pem -> ca.cert.pem, permissions_ca.cert.pem -> ca
//   DIR/private/ca.key.pem, identity_ca.key.pem -> ca.key.pem, permissions_ca.key.pem -> ca
//   DIR/enclaves/governance.xml, governance.p7s (S/MIME, signed by the permissions CA)
//   DIR/enclaves/<enclave>/cert.pem key.pem permissions.xml permissions.p7s and symlinks
//       identity_ca.cert.pem permissions_ca.cert.pem governance.p7s
// Keys: EC prime256v1 (DDS-Security 9.3.1), PKCS#8 PEM, unencrypted (as sros2), mode 0600.
// Certificates: X.509 v3, SHA-256, valid from now - 1 day for 3650 days, CA: BasicConstraints
// critical CA:TRUE pathlen 1, subject CN=sros2CA; enclave: CN=<enclave>, CA:FALSE.
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pronk/cli/security_keystore.hpp"
#include "pronk/common/openssl.hpp"

namespace pronk::cli::security {

namespace fs = std::filesystem;

namespace {

using openssl::BioPtr;
using openssl::KeyPtr;
using openssl::Pkcs7Ptr;
using openssl::X509Ptr;

void check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error(what + ": " + openssl::lastError("unknown OpenSSL error"));
}

std::string domainId() {
  const char* d = std::getenv("ROS_DOMAIN_ID");
  return (d == nullptr || *d == '\0') ? "0" : d;
}

std::string readFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeFile(const fs::path& p, const std::string& data, bool secret = false) {
  fs::remove(p);
  {
    std::ofstream f(p, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + p.string());
    f << data;
  }
  if (secret) fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write);
}

// sros2 create_symlink: keep a link that already resolves to the same file, else replace.
void symlink(const fs::path& target, const fs::path& link) {
  std::error_code ec;
  if (fs::exists(link, ec) && fs::equivalent(link, link.parent_path() / target, ec)) return;
  fs::remove(link);
  fs::create_symlink(target, link);
}

X509Ptr loadCert(const fs::path& p) {
  BioPtr b(BIO_new_file(p.c_str(), "r"));
  check(b != nullptr, "open " + p.string());
  X509Ptr c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  check(c != nullptr, "read certificate " + p.string());
  return c;
}

KeyPtr loadKey(const fs::path& p) {
  BioPtr b(BIO_new_file(p.c_str(), "r"));
  check(b != nullptr, "open " + p.string());
  KeyPtr k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  check(k != nullptr, "read private key " + p.string());
  return k;
}

std::string bioString(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return std::string(data, size_t(n));
}

void writeKey(EVP_PKEY* k, const fs::path& p) {
  BioPtr b(BIO_new(BIO_s_mem()));
  check(PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr) == 1,
        "encode key");  // PKCS#8 "BEGIN PRIVATE KEY"
  writeFile(p, bioString(b.get()), true);
}

void writeCert(X509* c, const fs::path& p) {
  BioPtr b(BIO_new(BIO_s_mem()));
  check(PEM_write_bio_X509(b.get(), c) == 1, "encode certificate");
  writeFile(p, bioString(b.get()));
}

// Key and certificate as sros2's build_key_and_cert: issuer = subject for a CA.
std::pair<X509Ptr, KeyPtr> buildKeyAndCert(const std::string& common_name, bool ca, X509* issuer,
                                           EVP_PKEY* issuer_key) {
  KeyPtr key(EVP_EC_gen("P-256"));
  check(key != nullptr, "generate EC P-256 key");
  X509Ptr cert(X509_new());
  check(cert != nullptr, "X509_new");
  X509_set_version(cert.get(), 2);
  unsigned char serial[20];
  check(RAND_bytes(serial, sizeof serial) == 1, "random serial");
  serial[0] &= 0x7f;  // positive, as x509.random_serial_number()
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  X509_NAME* name = X509_get_subject_name(cert.get());
  check(X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(common_name.c_str()), -1,
                                   -1, 0) == 1,
        "subject CN");
  X509_set_issuer_name(cert.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -24L * 3600);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), 3650L * 24 * 3600);
  X509_set_pubkey(cert.get(), key.get());
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer ? issuer : cert.get(), cert.get(), nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, NID_basic_constraints,
                                            ca ? "critical,CA:TRUE,pathlen:1" : "CA:FALSE");
  check(ext != nullptr, "basicConstraints");
  X509_add_ext(cert.get(), ext, -1);
  X509_EXTENSION_free(ext);
  check(X509_sign(cert.get(), issuer_key ? issuer_key : key.get(), EVP_sha256()) > 0, "sign cert");
  return {std::move(cert), std::move(key)};
}

// Detached, text-mode S/MIME signature (PKCS7_DETACHED | PKCS7_TEXT), as sros2 writes .p7s.
void smimeSign(const fs::path& cert_path, const fs::path& key_path, const fs::path& in,
               const fs::path& out) {
  const X509Ptr cert = loadCert(cert_path);
  const KeyPtr key = loadKey(key_path);
  const std::string content = readFile(in);
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  BioPtr data(BIO_new_mem_buf(content.data(), int(content.size())));
  Pkcs7Ptr p7(PKCS7_sign(cert.get(), key.get(), nullptr, data.get(), flags));
  check(p7 != nullptr, "sign " + in.string());
  BioPtr data2(BIO_new_mem_buf(content.data(), int(content.size())));
  BioPtr mem(BIO_new(BIO_s_mem()));
  check(SMIME_write_PKCS7(mem.get(), p7.get(), data2.get(), flags) == 1, "write S/MIME");
  writeFile(out, bioString(mem.get()));
}

// ------------------------------------------------------------------ keystore

// The default of sros2: authenticate, access control and encrypt everything on ROS_DOMAIN_ID.
const char* const kDefaultGovernance = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>0</id>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";

std::string printXml(tinyxml2::XMLDocument& doc) {
  tinyxml2::XMLPrinter p;
  doc.Print(&p);
  return p.CStr();
}

// Governance text with every domain_rule/domains/id set to ROS_DOMAIN_ID (as sros2 does).
std::string governanceForDomain(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error(source + ": not well-formed XML: " + doc.ErrorStr());
  auto* dds = doc.FirstChildElement("dds");
  auto* rules = dds ? dds->FirstChildElement("domain_access_rules") : nullptr;
  if (rules == nullptr || rules->FirstChildElement("domain_rule") == nullptr)
    throw std::runtime_error(source + ": expected dds/domain_access_rules/domain_rule");
  for (auto* r = rules->FirstChildElement("domain_rule"); r;
       r = r->NextSiblingElement("domain_rule")) {
    auto* domains = r->FirstChildElement("domains");
    if (domains == nullptr) throw std::runtime_error(source + ": domain_rule without domains");
    for (auto* id = domains->FirstChildElement("id"); id; id = id->NextSiblingElement("id"))
      id->SetText(domainId().c_str());
  }
  return printXml(doc);
}

}  // namespace

void signGovernance(const Keystore& ks, const std::string& governance_file) {
  const fs::path gov = ks.enclaves() / "governance.xml";
  if (!governance_file.empty()) {
    writeFile(gov, governanceForDomain(readFile(governance_file), governance_file));
  } else if (!fs::is_regular_file(gov)) {
    writeFile(gov, governanceForDomain(kDefaultGovernance, "default governance"));
  }
  smimeSign(ks.pub() / "permissions_ca.cert.pem", ks.priv() / "permissions_ca.key.pem", gov,
            ks.enclaves() / "governance.p7s");
}

void createKeystore(const Keystore& ks, const std::string& governance_file) {
  if (ks.valid()) throw std::runtime_error("keystore already exists: " + ks.root.string());
  for (const auto& d : {ks.root, ks.pub(), ks.priv(), ks.enclaves()}) fs::create_directories(d);
  fs::permissions(ks.priv(), fs::perms::owner_all);
  const char* req[] = {"public/permissions_ca.cert.pem", "private/permissions_ca.key.pem",
                       "public/identity_ca.cert.pem", "private/identity_ca.key.pem"};
  if (!std::all_of(std::begin(req), std::end(req),
                   [&](const char* f) { return fs::is_regular_file(ks.root / f); })) {
    auto [cert, key] = buildKeyAndCert("sros2CA", true, nullptr, nullptr);
    writeKey(key.get(), ks.priv() / "ca.key.pem");
    writeCert(cert.get(), ks.pub() / "ca.cert.pem");
    for (const char* f : {"permissions_ca.cert.pem", "identity_ca.cert.pem"})
      symlink("ca.cert.pem", ks.pub() / f);
    for (const char* f : {"permissions_ca.key.pem", "identity_ca.key.pem"})
      symlink("ca.key.pem", ks.priv() / f);
  }
  if (!governance_file.empty() || !fs::is_regular_file(ks.enclaves() / "governance.p7s"))
    signGovernance(ks, governance_file);
}

// rclpy validate_namespace: absolute, [A-Za-z0-9_] tokens separated by single '/', no token
// starting with a digit, no trailing '/' (except "/").
void validateEnclave(const std::string& e) {
  bool ok = !e.empty() && e.front() == '/' && e.size() < 256;
  if (ok && e != "/") {
    ok = e.back() != '/' && e.find("//") == std::string::npos;
    for (size_t i = 0; ok && i < e.size(); ++i) {
      const char c = e[i];
      ok = c == '/' || c == '_' || std::isalnum(static_cast<unsigned char>(c));
      if (ok && std::isdigit(static_cast<unsigned char>(c)) && e[i - 1] == '/') ok = false;
    }
  }
  if (!ok)
    throw std::invalid_argument("invalid enclave name '" + e + "' (expected e.g. /pronk/learner)");
}

namespace {

// ------------------------------------------------------------------ policy -> permissions

struct Rule {
  std::set<std::string> publish, subscribe;
  bool empty() const { return publish.empty() && subscribe.empty(); }
};

std::string delimit(const std::string& ns) {
  return (!ns.empty() && ns.back() == '/') ? ns : ns + "/";
}

// Fully qualified name of a <topic>/<service>/<action> in a <profile ns= node=> (sros2 XSL).
std::string fqn(const std::string& name, const std::string& ns, const std::string& node) {
  if (!name.empty() && name[0] == '/') return name;
  if (!name.empty() && name[0] == '~') return delimit(ns) + node + name.substr(1);
  return delimit(ns) + name;
}

const char* const kActionServices[] = {"/_action/cancel_goal", "/_action/get_result",
                                       "/_action/send_goal"};

void translate(const tinyxml2::XMLElement* group, const std::string& qualifier, const char* item,
               const std::string& ns, const std::string& node, Rule& rule) {
  auto is = [&](const char* attr) {
    const char* v = group->Attribute(attr);
    return v != nullptr && qualifier == v;
  };
  for (auto* e = group->FirstChildElement(item); e; e = e->NextSiblingElement(item)) {
    const std::string n = fqn(e->GetText() ? e->GetText() : "", ns, node);
    if (std::strcmp(item, "topic") == 0) {
      if (is("publish")) rule.publish.insert("rt" + n);
      if (is("subscribe")) rule.subscribe.insert("rt" + n);
    } else if (std::strcmp(item, "service") == 0) {
      if (is("request")) {
        rule.publish.insert("rq" + n + "Request");
        rule.subscribe.insert("rr" + n + "Reply");
      }
      if (is("reply")) {
        rule.publish.insert("rr" + n + "Reply");
        rule.subscribe.insert("rq" + n + "Request");
      }
    } else {  // action
      for (bool call : {true, false}) {
        if (!is(call ? "call" : "execute")) continue;
        auto& rq_side = call ? rule.publish : rule.subscribe;
        auto& rr_side = call ? rule.subscribe : rule.publish;
        for (const char* s : kActionServices) {
          rq_side.insert("rq" + n + s + "Request");
          rr_side.insert("rr" + n + s + "Reply");
        }
        rr_side.insert("rt" + n + "/_action/feedback");
        rr_side.insert("rt" + n + "/_action/status");
      }
    }
  }
}

void appendRule(tinyxml2::XMLDocument& doc, tinyxml2::XMLElement* grant, const char* kind,
                const Rule& rule) {
  auto* r = grant->InsertNewChildElement(kind);
  r->InsertNewChildElement("domains")->InsertNewChildElement("id")->SetText(domainId().c_str());
  for (const auto& [tag, topics] :
       {std::pair<const char*, const std::set<std::string>*>{"publish", &rule.publish},
        {"subscribe", &rule.subscribe}}) {
    if (topics->empty()) continue;
    auto* t = r->InsertNewChildElement(tag)->InsertNewChildElement("topics");
    for (const auto& name : *topics) t->InsertNewChildElement("topic")->SetText(name.c_str());
  }
  (void)doc;
}

std::string asn1TimeIso(const ASN1_TIME* t) {
  struct tm tm {};
  check(ASN1_TIME_to_tm(t, &tm) == 1, "certificate validity");
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string permissionsXml(const fs::path& policy_file, const std::string& enclave,
                           const fs::path& cert_path) {
  tinyxml2::XMLDocument in;
  if (in.LoadFile(policy_file.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error(policy_file.string() + ": " + in.ErrorStr());
  const auto* policy = in.FirstChildElement("policy");
  const auto* enclaves = policy ? policy->FirstChildElement("enclaves") : nullptr;
  if (enclaves == nullptr)
    throw std::runtime_error(policy_file.string() + ": expected policy/enclaves");
  const tinyxml2::XMLElement* found = nullptr;
  for (auto* e = enclaves->FirstChildElement("enclave"); e; e = e->NextSiblingElement("enclave")) {
    const char* p = e->Attribute("path");
    if (p != nullptr && enclave == p) found = e;
    if (p == nullptr) throw std::runtime_error(policy_file.string() + ": enclave without path");
  }
  if (found == nullptr)
    throw std::runtime_error(policy_file.string() + ": unable to find enclave \"" + enclave + "\"");
  const X509Ptr cert = loadCert(cert_path);
  const std::string not_before = asn1TimeIso(X509_get0_notBefore(cert.get()));
  const std::string not_after = asn1TimeIso(X509_get0_notAfter(cert.get()));

  tinyxml2::XMLDocument out;
  out.InsertEndChild(out.NewDeclaration());
  auto* dds = out.NewElement("dds");
  out.InsertEndChild(dds);
  dds->SetAttribute("xmlns:xsi", "http://www.w3.org/2001/XMLSchema-instance");
  dds->SetAttribute("xsi:noNamespaceSchemaLocation",
                    "http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd");
  auto* permissions = dds->InsertNewChildElement("permissions");
  for (auto* profiles = found->FirstChildElement("profiles"); profiles;
       profiles = profiles->NextSiblingElement("profiles")) {
    auto* grant = permissions->InsertNewChildElement("grant");
    grant->SetAttribute("name", enclave.c_str());
    grant->InsertNewChildElement("subject_name")->SetText(("CN=" + enclave).c_str());
    auto* validity = grant->InsertNewChildElement("validity");
    validity->InsertNewChildElement("not_before")->SetText(not_before.c_str());
    validity->InsertNewChildElement("not_after")->SetText(not_after.c_str());
    for (const char* q : {"DENY", "ALLOW"}) {
      Rule rule;
      for (auto* prof = profiles->FirstChildElement("profile"); prof;
           prof = prof->NextSiblingElement("profile")) {
        const std::string ns = prof->Attribute("ns") ? prof->Attribute("ns") : "/";
        const std::string node = prof->Attribute("node") ? prof->Attribute("node") : "";
        for (const auto& [group, item] : {std::pair<const char*, const char*>{"topics", "topic"},
                                          {"services", "service"},
                                          {"actions", "action"}}) {
          for (auto* g = prof->FirstChildElement(group); g; g = g->NextSiblingElement(group))
            translate(g, q, item, ns, node, rule);
        }
      }
      if (!rule.empty())
        appendRule(out, grant, std::strcmp(q, "DENY") == 0 ? "deny_rule" : "allow_rule", rule);
    }
    // Every rmw with a graph topic gets it (sros2: allow_ros_discovery_topic).
    Rule graph;
    graph.publish.insert("ros_discovery_info");
    graph.subscribe.insert("ros_discovery_info");
    appendRule(out, grant, "allow_rule", graph);
    grant->InsertNewChildElement("default")->SetText("DENY");
  }
  return printXml(out);
}

}  // namespace

void createPermission(const Keystore& ks, const std::string& enclave, const fs::path& policy) {
  validateEnclave(enclave);
  const fs::path dir = ks.enclaveDir(enclave);
  if (!fs::is_regular_file(dir / "cert.pem"))
    throw std::runtime_error("enclave " + enclave + " has no cert.pem in " + dir.string() +
                             " (run create-enclave first)");
  writeFile(dir / "permissions.xml", permissionsXml(policy, enclave, dir / "cert.pem"));
  smimeSign(ks.pub() / "permissions_ca.cert.pem", ks.priv() / "permissions_ca.key.pem",
            dir / "permissions.xml", dir / "permissions.p7s");
}

namespace {

// The wildcard policy sros2 gives a new enclave (policy/defaults/policy.xml, path rewritten).
std::string defaultPolicy(const std::string& enclave) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<policy version=\"0.2.0\">\n"
         "  <enclaves>\n    <enclave path=\"" +
         enclave +
         "\">\n      <profiles>\n        <profile ns=\"/\" node=\"default\">\n"
         "          <topics publish=\"ALLOW\" subscribe=\"ALLOW\"><topic>/*</topic></topics>\n"
         "          <services reply=\"ALLOW\" request=\"ALLOW\"><service>/*</service></services>\n"
         "          <actions call=\"ALLOW\" execute=\"ALLOW\"><action>/*</action></actions>\n"
         "        </profile>\n      </profiles>\n    </enclave>\n  </enclaves>\n</policy>\n";
}

}  // namespace

void createEnclave(const Keystore& ks, const std::string& enclave) {
  if (!ks.valid())
    throw std::runtime_error("not a valid keystore: " + ks.root.string() +
                             " (run create-keystore first)");
  validateEnclave(enclave);
  const fs::path dir = ks.enclaveDir(enclave);
  fs::create_directories(dir);
  // Relative targets without resolving links (os.path.relpath in sros2): the enclave's
  // identity_ca.cert.pem points at public/identity_ca.cert.pem, not at the file behind it.
  auto rel = [&](const fs::path& target) {
    return fs::absolute(target).lexically_normal().lexically_relative(
        fs::absolute(dir).lexically_normal());
  };
  for (const char* f : {"identity_ca.cert.pem", "permissions_ca.cert.pem"})
    symlink(rel(ks.pub() / f), dir / f);
  symlink(rel(ks.enclaves() / "governance.p7s"), dir / "governance.p7s");
  if (!fs::is_regular_file(dir / "cert.pem") || !fs::is_regular_file(dir / "key.pem")) {
    const X509Ptr ca = loadCert(ks.pub() / "identity_ca.cert.pem");
    const KeyPtr ca_key = loadKey(ks.priv() / "identity_ca.key.pem");
    auto [cert, key] = buildKeyAndCert(enclave, false, ca.get(), ca_key.get());
    writeKey(key.get(), dir / "key.pem");
    writeCert(cert.get(), dir / "cert.pem");
  }
  const fs::path tmp = dir / ".default_policy.xml";
  writeFile(tmp, defaultPolicy(enclave));
  try {
    createPermission(ks, enclave, tmp);
  } catch (...) {
    fs::remove(tmp);
    throw;
  }
  fs::remove(tmp);
}

std::vector<std::string> policyEnclaves(const fs::path& policy) {
  tinyxml2::XMLDocument in;
  if (in.LoadFile(policy.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error(policy.string() + ": " + in.ErrorStr());
  std::vector<std::string> out;
  const auto* p = in.FirstChildElement("policy");
  const auto* es = p ? p->FirstChildElement("enclaves") : nullptr;
  if (es == nullptr) throw std::runtime_error(policy.string() + ": expected policy/enclaves");
  for (auto* e = es->FirstChildElement("enclave"); e; e = e->NextSiblingElement("enclave"))
    if (e->Attribute("path")) out.emplace_back(e->Attribute("path"));
  return out;
}

std::vector<std::string> listEnclaves(const Keystore& ks) {
  std::vector<std::string> out;
  if (!fs::is_directory(ks.enclaves())) return out;
  for (const auto& e : fs::recursive_directory_iterator(ks.enclaves())) {
    if (e.path().filename() == "key.pem") {
      const std::string rel = fs::relative(e.path().parent_path(), ks.enclaves()).string();
      out.push_back(rel == "." ? "/" : "/" + rel);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace pronk::cli::security
