// The `bioforage campaign` and `bioforage report` commands: their flags (CLI11 through
// process/flags.h) and what they hand to the runner and the report. Tests call them in-process.
#ifndef BIOFORAGE_APP_CAMPAIGN_COMMAND_H_
#define BIOFORAGE_APP_CAMPAIGN_COMMAND_H_

#include <string>

namespace bioforage::campaign {

struct CommandEnv {
  std::string exe;       // the bioforage binary (campaign runs `exe run ...`)
  std::string data_dir;  // arenas/ and scripts/ are found here (process/paths.h DataDir())
  std::string python;    // the default interpreter for the plots (DefaultPython())
};

// `bioforage campaign SPEC --out DIR [--jobs J] [--shard i/n] [--first-domain D] [--report]
// [--python PATH]`; argv[0] is "campaign". Returns 0 if every run succeeded, 1 if any failed,
// 2 for bad input, 130 when stopped by SIGINT or SIGTERM.
int CampaignCommand(int argc, char** argv, const CommandEnv& env);

// `bioforage report DIR [DIR2 ...] [--out DIR] [--window W] [--python PATH]`; argv[0] is
// "report". Returns 0 with every table and plot written, 1 if the plots could not be made
// (report.md says why), 2 for bad input.
int ReportCommand(int argc, char** argv, const CommandEnv& env);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_CAMPAIGN_COMMAND_H_
