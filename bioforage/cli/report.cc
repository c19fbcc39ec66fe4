// bioforage report DIR [DIR2 ...] [--out DIR]: the paper's tables and figures from one or more
// campaign folders. The logic is in bioforage/campaign.cc.
#include "bioforage/campaign.h"
#include "bioforage/cli/commands.h"

namespace bioforage::cli {

campaign::CommandEnv CommandEnvironment();  // bioforage/cli/campaign.cc

int ReportMain(int argc, char** argv) {
  return campaign::ReportCommand(argc, argv, CommandEnvironment());
}

}  // namespace bioforage::cli
