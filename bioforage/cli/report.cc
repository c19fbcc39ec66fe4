// Placeholder until this subcommand is built.
#include <cstdio>

#include "bioforage/cli/commands.h"

namespace bioforage::cli {

int ReportMain(int, char**) {
  std::fprintf(stderr, "bioforage report: not built yet\n");
  return 1;
}

}  // namespace bioforage::cli
