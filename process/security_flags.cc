#include "process/security_flags.h"

namespace bioforage {

void AddSecureFlags(flags::App& app, SecureFlags* flags, bool identity_flag) {
  flags::Option* secure =
      app.add_option("--secure", flags->dir,
                     "DDS Security: authenticate, encrypt and access-control every DDS participant "
                     "with the credentials in DIR (made by `bioforage certs DIR`)")
          ->type_name("DIR")
          ->check(flags::ExistingDirectory)
          ->default_str("off (plain DDS)");
  if (!identity_flag) return;
  app.add_option("--identity", flags->identity,
                 "With --secure: the identity in DIR to use (world, supervisor, agent-N, observer)")
      ->type_name("NAME")
      ->default_str("this process's own")
      ->needs(secure);
}

std::vector<std::string> SecureChildArgs(const SecureFlags& flags, const std::string& identity) {
  if (!flags.enabled()) return {};
  return {"--secure", flags.dir, "--identity", identity};
}

}  // namespace bioforage
