// bioforage report DIR [DIR2 ...] [--out DIR]: the paper's tables and figures from one or more
// campaign folders. The logic is in app/report/ (app/campaign/command.cc: the flags).
#include "app/campaign/command.h"
#include "app/cli/commands.h"

namespace bioforage::cli {

campaign::CommandEnv CommandEnvironment();  // app/cli/campaign.cc

int ReportMain(int argc, char** argv) {
  return campaign::ReportCommand(argc, argv, CommandEnvironment());
}

}  // namespace bioforage::cli
