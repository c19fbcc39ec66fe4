// --secure DIR and --identity NAME, the DDS Security flags of every executable (world, agent,
// supervisor, and the bioforage tools that join a domain). DIR is a folder written by
// `bioforage certs DIR`; each process uses its own identity in it (world, supervisor, agent-N,
// observer) unless --identity names another one (a test's impostor does).
//
//   SecureFlags secure;
//   AddSecureFlags(app, &secure);
//   ... dds::OnNetwork(net, {secure.dir, secure.IdentityOr("world")}) (transport/security.h)
#ifndef BIOFORAGE_PROCESS_SECURITY_FLAGS_H_
#define BIOFORAGE_PROCESS_SECURITY_FLAGS_H_

#include <string>
#include <vector>

#include "process/flags.h"

namespace bioforage {

struct SecureFlags {
  std::string dir;       // empty: plain DDS
  std::string identity;  // empty: the process's own
  bool enabled() const { return !dir.empty(); }
  // --identity if given, else `own`.
  std::string IdentityOr(const std::string& own) const { return identity.empty() ? own : identity; }
};

// Adds --secure DIR (an existing folder; bad input exits 2 naming the flag) and, unless
// identity_flag is false (a launcher, which gives each child its own), --identity NAME.
void AddSecureFlags(flags::App& app, SecureFlags* flags, bool identity_flag = true);

// The arguments that give a child process `identity` in flags.dir: {"--secure", DIR,
// "--identity", NAME}, or none when security is off.
std::vector<std::string> SecureChildArgs(const SecureFlags& flags, const std::string& identity);

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_SECURITY_FLAGS_H_
