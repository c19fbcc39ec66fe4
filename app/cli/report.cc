// bioforage report DIR [DIR2 ...] [--out DIR]: the paper's tables and figures from one or more
// campaign folders. The logic is in app/report/ (report_command.cc: the flags).
#include "app/cli/commands.h"
#include "app/report/report_command.h"

namespace bioforage::cli {

campaign::CommandEnv CommandEnvironment();  // app/cli/campaign.cc

int ReportMain(int argc, char** argv) {
  return campaign::ReportCommand(argc, argv, CommandEnvironment());
}

}  // namespace bioforage::cli
