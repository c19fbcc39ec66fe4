#include "transport/security.h"

#include <dlfcn.h>
#include <openssl/pem.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "transport/openssl.h"

namespace bioforage::dds {
namespace {

using ossl::BioPtr;
using ossl::KeyPtr;
using ossl::Pkcs7Ptr;
using ossl::X509Ptr;

BioPtr OpenFile(const std::string& path) {
  BioPtr bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) throw SecurityError(path, "cannot read (run `bioforage certs DIR` first)");
  return bio;
}

X509Ptr ReadCert(const std::string& path) {
  X509Ptr cert(PEM_read_bio_X509(OpenFile(path).get(), nullptr, nullptr, nullptr));
  if (!cert) throw SecurityError(path, "not a PEM certificate: " + ossl::LastError());
  return cert;
}

// Verifies an S/MIME document as Cyclone's access control does (ac_PKCS7_document_check: the
// signer is the permissions CA itself, no chain).
void CheckSignedBy(const std::string& path, X509* ca, const std::string& ca_path) {
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(OpenFile(path).get(), &content));
  BioPtr content_owner(content);
  if (!p7) throw SecurityError(path, "not an S/MIME document: " + ossl::LastError());
  if (content == nullptr) throw SecurityError(path, "S/MIME document without its signed text");
  STACK_OF(X509)* signers = sk_X509_new_null();
  sk_X509_push(signers, ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  const int ok = PKCS7_verify(p7.get(), signers, nullptr, content, out.get(),
                              PKCS7_TEXT | PKCS7_NOVERIFY | PKCS7_NOINTERN);
  sk_X509_free(signers);
  if (ok != 1) {
    throw SecurityError(path, "not signed by the permissions CA " + ca_path +
                                  " (signed by another CA?): " + ossl::LastError());
  }
}

void CheckIssuedBy(const std::string& path, X509* ca, const std::string& ca_path) {
  X509Ptr cert = ReadCert(path);
  KeyPtr ca_key(X509_get_pubkey(ca));
  if (!ca_key || X509_verify(cert.get(), ca_key.get()) != 1) {
    ERR_clear_error();
    throw SecurityError(path, "not issued by the identity CA " + ca_path);
  }
}

}  // namespace

SecurityFiles FilesIn(const std::string& dir, const std::string& identity) {
  const std::string d = dir + "/";
  return SecurityFiles{d + "ca.pem",
                       d + "ca.key",
                       d + "governance.xml",
                       d + "governance.p7s",
                       d + identity + ".pem",
                       d + identity + ".key",
                       d + identity + ".permissions.xml",
                       d + identity + ".permissions.p7s"};
}

std::string AgentIdentity(int id) { return "agent-" + std::to_string(id); }

void CheckCredentials(const SecurityFiles& f) {
  for (const std::string* p : {&f.ca_cert, &f.governance, &f.cert, &f.key, &f.permissions}) {
    if (!std::filesystem::is_regular_file(*p)) {
      throw SecurityError(*p,
                          "missing (make the credentials with `bioforage certs DIR`; an "
                          "agent id beyond them needs `bioforage certs DIR --robots N`)");
    }
  }
  X509Ptr ca = ReadCert(f.ca_cert);
  CheckIssuedBy(f.cert, ca.get(), f.ca_cert);
  CheckSignedBy(f.governance, ca.get(), f.ca_cert);
  CheckSignedBy(f.permissions, ca.get(), f.ca_cert);
}

std::string SecurityPluginDir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) == 0 ||
      info.dli_fname == nullptr) {
    return "";
  }
  const std::filesystem::path lib_dir = std::filesystem::path(info.dli_fname).parent_path();
  for (const auto& dir : {lib_dir / "libddsc0debian", lib_dir}) {
    if (std::filesystem::exists(dir / "libdds_security_auth.so")) return dir.string();
  }
  return "";
}

void SetSecurityProperties(dds_qos_t* qos, const SecurityFiles& f) {
  const std::string plugins = SecurityPluginDir();
  // Without the folder, Cyclone searches the library path for the plain names.
  auto lib = [&](const char* name) {
    return plugins.empty() ? std::string(name) : plugins + "/lib" + name + ".so";
  };
  const auto file = [](const std::string& path) {
    return "file:" + std::filesystem::absolute(path).string();
  };
  const std::pair<const char*, std::string> props[] = {
      {"dds.sec.auth.library.path", lib("dds_security_auth")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", lib("dds_security_crypto")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", lib("dds_security_ac")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", file(f.ca_cert)},
      {"dds.sec.auth.identity_certificate", file(f.cert)},
      {"dds.sec.auth.private_key", file(f.key)},
      {"dds.sec.access.permissions_ca", file(f.ca_cert)},
      {"dds.sec.access.governance", file(f.governance)},
      {"dds.sec.access.permissions", file(f.permissions)},
  };
  for (const auto& [name, value] : props) dds_qset_prop(qos, name, value.c_str());
  spdlog::info("DDS Security on: identity {}, plugins {}", f.cert,
               plugins.empty() ? "from the library path" : "in " + plugins);
}

}  // namespace bioforage::dds
