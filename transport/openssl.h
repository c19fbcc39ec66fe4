// Owning pointers over the OpenSSL objects that DDS Security's credentials are made of
// (certificates, keys, S/MIME documents), and OpenSSL's last error as text. Used by the
// credential checks (transport/security.cc) and by `bioforage certs` (app/cli/certs.cc).
#ifndef BIOFORAGE_TRANSPORT_OPENSSL_H_
#define BIOFORAGE_TRANSPORT_OPENSSL_H_

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <memory>
#include <string>

namespace bioforage::ossl {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;

// OpenSSL's last error (or "no detail"), and clears the error queue.
inline std::string LastError() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

}  // namespace bioforage::ossl

#endif  // BIOFORAGE_TRANSPORT_OPENSSL_H_
