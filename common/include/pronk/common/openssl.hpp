// OpenSSL helpers shared by the DDS-Security checks (services/src/security.cpp) and the SROS2
// keystore (tools/cli/src/security_keystore.cpp): owning pointers for the OpenSSL objects and the
// last error as text. Header-only, so pronk::common itself does not link OpenSSL; include it
// only from code that links OpenSSL::Crypto.
#pragma once

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <memory>
#include <string>

namespace pronk::openssl {

/// The oldest queued OpenSSL error as text (the queue is cleared), or if_none when there is none.
inline std::string lastError(const char* if_none = "no OpenSSL detail") {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return if_none;
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

template <typename T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
inline void freeCertStack(STACK_OF(X509) * s) { sk_X509_free(s); }

using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using CertStackPtr = std::unique_ptr<STACK_OF(X509), Deleter<STACK_OF(X509), freeCertStack>>;

}  // namespace pronk::openssl
