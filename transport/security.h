// DDS Security for a participant, with Cyclone's bundled plugins (authentication, access control,
// cryptography: libdds_security_{auth,ac,crypto}.so, shipped by Debian's libddsc0debian).
//
// `bioforage certs DIR` (app/cli/certs.cc) writes the credentials; this file knows where each one
// lives in DIR (FilesIn) and turns them into the participant QoS properties (dds.sec.*) Cyclone
// reads. The layout of DIR, for identity NAME (world, supervisor, agent-N, observer):
//
//   ca.pem                      the identity CA and the permissions CA (one self-signed CA)
//   ca.key                      its private key (only `bioforage certs` needs it)
//   governance.xml / .p7s       the domain rules (discovery, liveliness, RTPS, data: ENCRYPT),
//                               S/MIME signed by the permissions CA
//   NAME.pem / NAME.key         the identity certificate (CN=NAME, O=bioforage) and its key
//   NAME.permissions.xml / .p7s what NAME may publish and subscribe to, S/MIME signed by the CA
#ifndef BIOFORAGE_TRANSPORT_SECURITY_H_
#define BIOFORAGE_TRANSPORT_SECURITY_H_

#include <dds/dds.h>

#include <string>

#include "core/config.h"

namespace bioforage::dds {

// Which credentials a participant uses: none (plain DDS) when dir is empty.
struct SecurityOptions {
  std::string dir;       // a folder written by `bioforage certs`
  std::string identity;  // world, supervisor, agent-N, observer
  bool enabled() const { return !dir.empty(); }
};

// The files of `identity` in `dir` (the layout above).
struct SecurityFiles {
  std::string ca_cert;
  std::string ca_key;
  std::string governance_xml;
  std::string governance;  // .p7s
  std::string cert;
  std::string key;
  std::string permissions_xml;
  std::string permissions;  // .p7s
};
SecurityFiles FilesIn(const std::string& dir, const std::string& identity);

// The identity of agent `id`: "agent-<id>".
std::string AgentIdentity(int id);

// Bad credentials: a file missing, a document not signed by the CA of DIR, a certificate not
// issued by it. Exit code kExitBadInput (a ConfigError naming the file).
class SecurityError : public ConfigError {
 public:
  SecurityError(const std::string& file, const std::string& message)
      : ConfigError(file, 0, message) {}
};

// Checks, before Cyclone sees them, what its plugins would refuse with a vaguer message: every
// file is there, the identity certificate is issued by ca.pem, the governance and permissions
// documents are S/MIME signed by ca.pem (verified as Cyclone's access control does). Throws
// SecurityError.
void CheckCredentials(const SecurityFiles& files);

// Adds the dds.sec.* properties (plugins, identity CA, certificate, key, permissions CA,
// governance, permissions) to a participant QoS.
void SetSecurityProperties(dds_qos_t* qos, const SecurityFiles& files);

// The folder holding Cyclone's security plugins (next to libddsc, or its libddsc0debian/
// subfolder as Debian ships them); empty if none is found.
std::string SecurityPluginDir();

}  // namespace bioforage::dds

#endif  // BIOFORAGE_TRANSPORT_SECURITY_H_
