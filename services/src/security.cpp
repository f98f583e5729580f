// DDS-Security configuration from the ROS 2 environment and an SROS2 keystore (security.hpp).
#include "pronk/services/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "pronk/common/openssl.hpp"

namespace pronk::services {

namespace {

using openssl::BioPtr;
using openssl::CertStackPtr;
using openssl::KeyPtr;
using openssl::Pkcs7Ptr;
using openssl::StorePtr;
using openssl::X509Ptr;

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? std::string() : std::string(v);
}

bool isDirectory(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool isFile(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("SECURITY ERROR: " + file + ": " + what);
}

X509Ptr loadCert(const std::string& path) {
  BioPtr bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) fail(path, "cannot open (" + openssl::lastError() + ")");
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(path, "not a PEM certificate (" + openssl::lastError() + ")");
  return cert;
}

KeyPtr loadKey(const std::string& path) {
  BioPtr bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) fail(path, "cannot open (" + openssl::lastError() + ")");
  KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) fail(path, "not an unencrypted PEM private key (" + openssl::lastError() + ")");
  return key;
}

// Detached S/MIME signature (as sros2 and `openssl smime -sign -text` write it) made by `ca`.
void verifySigned(const std::string& path, X509* ca) {
  BioPtr in(BIO_new_file(path.c_str(), "r"));
  if (!in) fail(path, "cannot open (" + openssl::lastError() + ")");
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7) fail(path, "not an S/MIME signed document (" + openssl::lastError() + ")");
  CertStackPtr signers(sk_X509_new_null());
  sk_X509_push(signers.get(), ca);
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  // NOINTERN: the signer must be the permissions CA itself, not a certificate carried inside.
  const int flags = PKCS7_TEXT | PKCS7_NOINTERN | PKCS7_NOVERIFY;
  if (PKCS7_verify(p7.get(), signers.get(), store.get(), content.get(), out.get(), flags) != 1) {
    fail(path,
         "signature verification against permissions_ca.cert.pem failed (file tampered with or "
         "signed by another CA: " +
             openssl::lastError() + ")");
  }
}

}  // namespace

SecurityOptions securityOptionsFromEnvironment() {
  SecurityOptions o;
  o.enable = env("ROS_SECURITY_ENABLE") == "true";
  o.enforce = env("ROS_SECURITY_STRATEGY") == "Enforce";
  o.keystore = env("ROS_SECURITY_KEYSTORE");
  o.enclave_override = env("ROS_SECURITY_ENCLAVE_OVERRIDE");
  return o;
}

std::string secureRoot(const SecurityOptions& options, const std::string& enclave) {
  if (options.keystore.empty()) return "";
  std::string name = options.enclave_override.empty() ? enclave : options.enclave_override;
  while (!name.empty() && name.front() == '/') name.erase(0, 1);
  std::string dir = options.keystore;
  if (dir.back() != '/') dir += '/';
  dir += "enclaves";
  if (!name.empty()) dir += "/" + name;
  return isDirectory(dir) ? dir : "";
}

namespace {
const char* const kRequired[] = {"identity_ca.cert.pem",    "cert.pem",       "key.pem",
                                 "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"};
}

void verifyEnclaveArtifacts(const std::string& dir) {
  for (const char* f : kRequired) {
    if (!isFile(dir + "/" + f)) fail(dir + "/" + f, "missing");
  }
  const X509Ptr identity_ca = loadCert(dir + "/identity_ca.cert.pem");
  const X509Ptr cert = loadCert(dir + "/cert.pem");
  const KeyPtr key = loadKey(dir + "/key.pem");
  EVP_PKEY* ca_pub = X509_get0_pubkey(identity_ca.get());
  if (ca_pub == nullptr || X509_verify(cert.get(), ca_pub) != 1) {
    ERR_clear_error();
    fail(dir + "/cert.pem", "not signed by identity_ca.cert.pem");
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    fail(dir + "/key.pem", "does not match cert.pem");
  }
  const X509Ptr permissions_ca = loadCert(dir + "/permissions_ca.cert.pem");
  verifySigned(dir + "/governance.p7s", permissions_ca.get());
  verifySigned(dir + "/permissions.p7s", permissions_ca.get());
}

PropertyList securityProperties(const std::string& dir) {
  verifyEnclaveArtifacts(dir);
  const std::string uri = "file://" + dir + "/";
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  PropertyList p = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", uri + "identity_ca.cert.pem"},
      {auth + "identity_certificate", uri + "cert.pem"},
      {auth + "private_key", uri + "key.pem"},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", uri + "permissions_ca.cert.pem"},
      {access + "governance", uri + "governance.p7s"},
      {access + "permissions", uri + "permissions.p7s"},
  };
  if (isFile(dir + "/crl.pem")) p.emplace_back(auth + "identity_crl", uri + "crl.pem");
  return p;
}

PropertyList securityPropertiesFor(const SecurityOptions& options, const std::string& enclave) {
  if (!options.enable) return {};
  const std::string name = options.enclave_override.empty() ? enclave : options.enclave_override;
  const std::string root = secureRoot(options, enclave);
  std::string missing;
  if (root.empty()) {
    missing = "unable to find a folder matching the name '" + name + "' in '" +
              (options.keystore.empty() ? std::string("(ROS_SECURITY_KEYSTORE unset)")
                                        : options.keystore + "/enclaves") +
              "'";
  } else {
    for (const char* f : kRequired) {
      if (!isFile(root + "/" + f)) {
        missing = "couldn't find all security files: " + root + "/" + f + " is missing";
        break;
      }
    }
  }
  if (!missing.empty()) {
    if (options.enforce) {
      throw std::runtime_error("SECURITY ERROR: " + missing + " (ROS_SECURITY_STRATEGY=Enforce)");
    }
    std::fprintf(stderr, "[pronk security] WARNING: %s; running unsecured (Permissive)\n",
                 missing.c_str());
    return {};
  }
  return securityProperties(root);
}

}  // namespace pronk::services
