// The `bioforage report` command: its flags (CLI11 through process/flags.h) and what it hands to
// the report (app/report/report.h). Tests call it in-process. Also what the campaign command
// above it (app/campaign/command.h) shares with it: the machine's environment, the --python
// flag and the way a command runs.
#ifndef BIOFORAGE_APP_REPORT_REPORT_COMMAND_H_
#define BIOFORAGE_APP_REPORT_REPORT_COMMAND_H_

#include <functional>
#include <string>

#include "process/flags.h"

namespace bioforage::campaign {

struct CommandEnv {
  std::string exe;       // the bioforage binary (campaign runs `exe run ...`)
  std::string data_dir;  // arenas/ and scripts/ are found here (process/paths.h DataDir())
  std::string python;    // the default interpreter for the plots (DefaultPython())
};

// `bioforage report DIR [DIR2 ...] [--out DIR] [--window W] [--python PATH]`; argv[0] is
// "report". Returns 0 with every table and plot written, 1 if the plots could not be made
// (report.md says why), 2 for bad input.
int ReportCommand(int argc, char** argv, const CommandEnv& env);

// RunApp (process/flags.h) for a command that may run again in the same process (the tests):
// the logger named after the command is dropped first.
int RunNamedCommand(flags::App& app, CommonFlags& common, int argc, char** argv,
                    const std::function<int()>& body);

// --python PATH, the interpreter of the plots, defaulting to env.python.
void AddPythonFlag(flags::App& app, std::string* python, const CommandEnv& env);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_REPORT_REPORT_COMMAND_H_
