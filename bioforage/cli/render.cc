// Placeholder until this subcommand is built.
#include <cstdio>

#include "bioforage/cli/commands.h"

namespace bioforage::cli {

int RenderMain(int, char**) {
  std::fprintf(stderr, "bioforage render: not built yet\n");
  return 1;
}

}  // namespace bioforage::cli
