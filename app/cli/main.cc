// bioforage: the user's entry point.
//   bioforage run       one experiment: world + supervisor + N agents over DDS
//   bioforage record    print a run's binary record
//   bioforage render    draw a recorded run (PNG or video)
//   bioforage campaign  run every combination of a campaign spec, J at a time
//   bioforage report    the paper's tables and figures from campaign folders
//   bioforage topics    a running experiment's DDS topics, writers and readers
//   bioforage echo      a topic's samples live, one line each
//   bioforage bench     speed against the DDS round trip, per team size and stage
// Each subcommand parses its own flags (process/flags.h): `bioforage COMMAND --help`.
#include <cstdio>
#include <cstring>
#include <string>

#include "app/cli/commands.h"
#include "process/flags.h"

namespace {

struct Command {
  const char* name;
  const char* help;
  int (*main)(int argc, char** argv);
};

constexpr Command kCommands[] = {
    {"run", "Run one experiment: the world, the supervisor and N agents over DDS",
     bioforage::cli::RunMain},
    {"record", "Print a run record (DIR/run.pb), one entry per line", bioforage::cli::RecordMain},
    {"render", "Draw a recorded run top-down: a PNG of one cycle or a video",
     bioforage::cli::RenderMain},
    {"campaign", "Run every combination of a campaign spec, J runs at a time",
     bioforage::cli::CampaignMain},
    {"report", "The paper's tables and figures from campaign folders", bioforage::cli::ReportMain},
    {"topics", "List a running experiment's DDS topics with their writers and readers",
     bioforage::cli::TopicsMain},
    {"echo", "Print a topic's samples live, one line each (read-only)", bioforage::cli::EchoMain},
    {"bench", "Speed: the DDS round trip, then 4, 16 and 64 robots in lockstep, per stage",
     bioforage::cli::BenchMain},
    {"certs", "Make DDS Security credentials (CA, identities, permissions) for --secure",
     bioforage::cli::CertsMain},
};

}  // namespace

int main(int argc, char** argv) {
  // A subcommand gets the rest of the command line, its own name as argv[0].
  if (argc >= 2) {
    for (const Command& c : kCommands) {
      if (std::strcmp(argv[1], c.name) == 0) return c.main(argc - 1, argv + 1);
    }
    if (argv[1][0] != '-') {
      std::fprintf(stderr, "bioforage: unknown command '%s'; run bioforage --help for the list\n",
                   argv[1]);
      return bioforage::kExitBadInput;
    }
  }
  bioforage::flags::App app(
      "bioforage: the emergence of diversity in a group of identical bio-robots, "
      "reproduced over DDS",
      "bioforage");
  bioforage::CommonFlags common;
  bioforage::AddCommonFlags(app, "bioforage", &common);
  for (const Command& c : kCommands) app.add_subcommand(c.name, c.help);
  app.require_subcommand(1);
  app.footer("Run `bioforage COMMAND --help` for the flags of each command.");
  return bioforage::RunApp(app, common, argc, argv, [] {
    return bioforage::kExitOk;  // not reached: a known command was dispatched above
  });
}
