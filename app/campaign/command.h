// The `bioforage campaign` command: its flags (CLI11 through process/flags.h) and what it hands
// to the runner (and, with --report, to the report: app/report/report_command.h, the layer
// below). Tests call it in-process.
#ifndef BIOFORAGE_APP_CAMPAIGN_COMMAND_H_
#define BIOFORAGE_APP_CAMPAIGN_COMMAND_H_

#include "app/report/report_command.h"

namespace bioforage::campaign {

// `bioforage campaign SPEC --out DIR [--jobs J] [--shard i/n] [--first-domain D] [--report]
// [--python PATH]`; argv[0] is "campaign". Returns 0 if every run succeeded, 1 if any failed,
// 2 for bad input, 130 when stopped by SIGINT or SIGTERM.
int CampaignCommand(int argc, char** argv, const CommandEnv& env);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_COMMAND_H_
