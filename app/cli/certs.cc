// bioforage certs DIR: the DDS Security credentials of a run (--secure DIR), made with OpenSSL's
// C API: a CA (identity CA and permissions CA in one), one identity per process (world,
// supervisor, agent-0 .. agent-(N-1), observer), the governance (discovery, liveliness, RTPS and
// data protection ENCRYPT; no unauthenticated participant) and one permissions document per
// identity, each S/MIME signed by the CA. The layout of DIR is transport/security.h's.
//
// Who may do what (the grants below), by topic of transport/topics.h:
//   world       publishes sensor frames (partitions robot*), world state, target contacts;
//               subscribes to motor commands (robot*) and target state
//   supervisor  publishes target state and Rw; subscribes to world state and agent telemetry
//   agent-N     publishes motor commands in robotN only and its telemetry; subscribes to sensor
//               frames in robotN only and to the Rw
//   observer    subscribes to world state, target state, target contacts, Rw and telemetry;
//               publishes nothing and reads no camera
//
// Run again on the same DIR with a larger --robots: the CA is kept, and the identities and
// permissions of the new agents are added (every process of an older run still verifies).
#include <openssl/ec.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "core/config.h"
#include "core/util/atomic_file.h"
#include "process/flags.h"
#include "transport/openssl.h"
#include "transport/security.h"
#include "transport/topics.h"

namespace bioforage::cli {
namespace {

using ossl::BioPtr;
using ossl::KeyPtr;
using ossl::Pkcs7Ptr;
using ossl::X509Ptr;

// Throws with OpenSSL's last error unless ok.
void Require(bool ok, const std::string& what) {
  if (ok) return;
  throw std::runtime_error("bioforage certs: " + what + ": " + ossl::LastError());
}

// The text of a memory BIO.
std::string Text(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<size_t>(n));
}

// An EC P-256 key (one of the two key types Cyclone's authentication plugin accepts).
KeyPtr NewKey() {
  KeyPtr key(EVP_EC_gen("prime256v1"));
  Require(key != nullptr, "generate an EC P-256 key");
  return key;
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  Require(ext != nullptr && X509_add_ext(cert, ext, -1) == 1, "add a certificate extension");
  X509_EXTENSION_free(ext);
}

// A certificate for CN=`name`, O=bioforage with `key`, signed by issuer/issuer_key (itself when
// issuer is null: the CA).
X509Ptr NewCert(const std::string& name, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
                int days) {
  X509Ptr cert(X509_new());
  Require(cert != nullptr, "allocate a certificate");
  X509_set_version(cert.get(), 2);
  unsigned char serial[8];
  Require(RAND_bytes(serial, sizeof serial) == 1, "draw a serial number");
  serial[0] &= 0x7f;
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(days) * 86400);
  X509_set_pubkey(cert.get(), key);
  X509_NAME* subject = X509_get_subject_name(cert.get());
  auto add = [&](const char* field, const std::string& v) {
    X509_NAME_add_entry_by_txt(subject, field, MBSTRING_ASC,
                               reinterpret_cast<const unsigned char*>(v.c_str()), -1, -1, 0);
  };
  add("O", "bioforage");
  add("CN", name);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  X509_set_issuer_name(cert.get(), X509_get_subject_name(signer));
  if (issuer == nullptr) {
    AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    AddExtension(cert.get(), signer, NID_key_usage,
                 "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    AddExtension(cert.get(), signer, NID_basic_constraints, "CA:FALSE");
    AddExtension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  Require(X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) > 0,
          "sign the certificate of " + name);
  return cert;
}

std::string CertPem(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  Require(PEM_write_bio_X509(out.get(), cert) == 1, "write a certificate");
  return Text(out.get());
}

// A private key file, readable by its owner only.
void WriteKey(const std::string& path, EVP_PKEY* key) {
  BioPtr out(BIO_new(BIO_s_mem()));
  Require(PEM_write_bio_PrivateKey(out.get(), key, nullptr, nullptr, 0, nullptr, nullptr) == 1,
          "write a private key");
  WriteFileAtomically(path, Text(out.get()));
  chmod(path.c_str(), 0600);
}

// `text` S/MIME signed (detached, text/plain) by the CA, as `openssl smime -sign -text` does:
// the form Cyclone's access control verifies.
std::string SmimeSign(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  BioPtr in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Pkcs7Ptr p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  Require(p7 != nullptr, "S/MIME sign");
  BioPtr out(BIO_new(BIO_s_mem()));
  Require(SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) == 1, "write S/MIME");
  return Text(out.get());
}

// "YYYY-MM-DDTHH:MM:SS" (UTC) for t.
std::string IsoTime(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

constexpr const char* kXmlHead =
    "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
    "xsi:noNamespaceSchemaLocation=\"https://www.omg.org/spec/DDS-SECURITY/20170901/"
    "omg_shared_ca_%s.xsd\">\n";
constexpr const char* kDomains =
    "<domains><id_range><min>0</min><max>230</max></id_range></domains>\n";

std::string XmlHead(const std::string& schema) {
  char buf[512];
  std::snprintf(buf, sizeof buf, kXmlHead, schema.c_str());
  return buf;
}

std::string Governance() {
  return XmlHead("governance") + "<domain_access_rules><domain_rule>\n" + kDomains +
         "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "<enable_join_access_control>true</enable_join_access_control>\n"
         "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "<rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
         "<topic_access_rules><topic_rule>\n"
         "<topic_expression>*</topic_expression>\n"
         "<enable_discovery_protection>true</enable_discovery_protection>\n"
         "<enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "<enable_read_access_control>true</enable_read_access_control>\n"
         "<enable_write_access_control>true</enable_write_access_control>\n"
         "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "<data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "</topic_rule></topic_access_rules>\n"
         "</domain_rule></domain_access_rules>\n</dds>\n";
}

// One publish or subscribe rule: a topic, in a partition ("" the default partition).
struct Rule {
  bool publish;
  const char* topic;
  std::string partition;
};

std::vector<Rule> GrantOf(const std::string& identity, int agent) {
  using namespace topics;  // NOLINT: the topic names of transport/topics.h
  if (identity == "world") {
    return {{true, kSensorFrame, "robot*"},
            {true, kWorldState, ""},
            {true, kTargetContact, ""},
            {false, kMotorCommand, "robot*"},
            {false, kTargetState, ""}};
  }
  if (identity == "supervisor") {
    return {{true, kTargetState, ""},
            {true, kReward, ""},
            {false, kWorldState, ""},
            {false, kAgentTelemetry, ""}};
  }
  if (identity == "observer") {
    // The run's world state only, what `bioforage run`'s progress line and live view read:
    // no camera frame, no agent's telemetry, and it writes nothing.
    return {{false, kWorldState, ""},
            {false, kTargetState, ""},
            {false, kTargetContact, ""},
            {false, kReward, ""}};
  }
  const std::string own = RobotPartition(agent);
  return {{true, kMotorCommand, own},
          {true, kAgentTelemetry, ""},
          {false, kSensorFrame, own},
          {false, kReward, ""}};
}

std::string Permissions(const std::string& identity, int agent, int days) {
  const std::time_t now = std::time(nullptr);
  std::string x = XmlHead("permissions") + "<permissions>\n<grant name=\"" + identity +
                  "\">\n<subject_name>CN=" + identity + ",O=bioforage</subject_name>\n" +
                  "<validity><not_before>" + IsoTime(now - 86400) + "</not_before><not_after>" +
                  IsoTime(now + static_cast<std::time_t>(days) * 86400) +
                  "</not_after></validity>\n<allow_rule>\n" + kDomains;
  for (const Rule& r : GrantOf(identity, agent)) {
    const char* kind = r.publish ? "publish" : "subscribe";
    x += std::string("<") + kind + "><topics><topic>" + r.topic + "</topic></topics>";
    if (!r.partition.empty()) {
      x += "<partitions><partition>" + r.partition + "</partition></partitions>";
    }
    x += std::string("</") + kind + ">\n";
  }
  return x + "</allow_rule>\n<default>DENY</default>\n</grant>\n</permissions>\n</dds>\n";
}

struct Ca {
  X509Ptr cert;
  KeyPtr key;
};

// The CA of dir: kept if both its files are there, made otherwise.
Ca LoadOrMakeCa(const dds::SecurityFiles& f, int days, bool* made) {
  Ca ca;
  *made = !(std::filesystem::exists(f.ca_cert) && std::filesystem::exists(f.ca_key));
  if (*made) {
    ca.key = NewKey();
    ca.cert = NewCert("bioforage CA", ca.key.get(), nullptr, nullptr, days);
    WriteKey(f.ca_key, ca.key.get());
    WriteFileAtomically(f.ca_cert, CertPem(ca.cert.get()));
    return ca;
  }
  BioPtr c(BIO_new_file(f.ca_cert.c_str(), "r"));
  BioPtr k(BIO_new_file(f.ca_key.c_str(), "r"));
  Require(c && k, "read " + f.ca_cert + " and " + f.ca_key);
  ca.cert.reset(PEM_read_bio_X509(c.get(), nullptr, nullptr, nullptr));
  ca.key.reset(PEM_read_bio_PrivateKey(k.get(), nullptr, nullptr, nullptr));
  Require(ca.cert && ca.key, "read the CA in " + f.ca_cert);
  return ca;
}

// Writes identity's certificate, key and signed permissions.
void MakeIdentity(const std::string& dir, const std::string& identity, int agent, const Ca& ca,
                  int days) {
  const dds::SecurityFiles f = dds::FilesIn(dir, identity);
  KeyPtr key = NewKey();
  X509Ptr cert = NewCert(identity, key.get(), ca.cert.get(), ca.key.get(), days);
  WriteKey(f.key, key.get());
  WriteFileAtomically(f.cert, CertPem(cert.get()));
  const std::string permissions = Permissions(identity, agent, days);
  WriteFileAtomically(f.permissions_xml, permissions);
  WriteFileAtomically(f.permissions, SmimeSign(permissions, ca.cert.get(), ca.key.get()));
}

}  // namespace

int CertsMain(int argc, char** argv) {
  flags::App app(
      "bioforage certs DIR: DDS Security credentials for `bioforage run --secure DIR`: a CA, one "
      "identity per process, the governance and signed permissions",
      "bioforage certs");
  CommonFlags common;
  AddCommonFlags(app, "bioforage certs", &common);
  std::string dir;
  int robots = LoadConfigOrDefault("").robots();
  int days = 3650;
  app.add_option("DIR", dir, "Folder for the credentials (created; an existing CA in it is kept)")
      ->required()
      ->type_name("DIR");
  app.add_option("--robots", robots, "Agents to make identities for: agent-0 .. agent-(N-1)")
      ->type_name("N")
      ->check(flags::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--days", days, "Validity of the certificates and permissions (days)")
      ->type_name("D")
      ->check(flags::Range(1, 36500))
      ->capture_default_str();
  app.footer(
      "Run it again with a larger --robots to add agents: the CA is kept. Keep DIR/ca.key "
      "private: whoever has it can make any identity.");
  return RunApp(app, common, argc, argv, [&] {
    std::filesystem::create_directories(dir);
    const dds::SecurityFiles shared = dds::FilesIn(dir, "");
    bool made = false;
    const Ca ca = LoadOrMakeCa(shared, days, &made);
    const std::string governance = Governance();
    WriteFileAtomically(shared.governance_xml, governance);
    WriteFileAtomically(shared.governance, SmimeSign(governance, ca.cert.get(), ca.key.get()));
    std::vector<std::string> names = {"world", "supervisor", "observer"};
    for (const std::string& n : names) MakeIdentity(dir, n, -1, ca, days);
    for (int r = 0; r < robots; ++r) MakeIdentity(dir, dds::AgentIdentity(r), r, ca, days);
    std::printf(
        "bioforage certs: %s CA, governance and %d identities (world, supervisor, "
        "observer, agent-0..agent-%d) in %s\n",
        made ? "a new" : "the existing", robots + 3, robots - 1, dir.c_str());
    return kExitOk;
  });
}

}  // namespace bioforage::cli
