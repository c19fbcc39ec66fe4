// bioforage: the user's entry point.
//   bioforage run       one experiment: world + supervisor + N agents over DDS
//   bioforage record    print a run's binary record
//   bioforage render    draw a recorded run (PNG or video)
//   bioforage campaign  run every combination of a campaign spec, J at a time
//   bioforage report    the paper's tables and figures from campaign folders
#include <cstdio>
#include <cstring>
#include <string>

#include "app/cli/commands.h"

namespace {

constexpr char kUsage[] =
    "usage: bioforage COMMAND [ARGS]\n"
    "  run       run one experiment (bioforage run --help)\n"
    "  record    print a run record: bioforage record DIR/run.pb [--only KIND]\n"
    "  render    draw a recorded run: bioforage render DIR/run.pb --out FILE.png|.mp4\n"
    "  campaign  run a campaign: bioforage campaign SPEC --jobs J --out DIR\n"
    "  report    tables and figures: bioforage report DIR\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command == "run") return bioforage::cli::RunMain(argc - 1, argv + 1);
  if (command == "record") return bioforage::cli::RecordMain(argc - 1, argv + 1);
  if (command == "render") return bioforage::cli::RenderMain(argc - 1, argv + 1);
  if (command == "campaign") return bioforage::cli::CampaignMain(argc - 1, argv + 1);
  if (command == "report") return bioforage::cli::ReportMain(argc - 1, argv + 1);
  if (command == "topics") return bioforage::cli::TopicsMain(argc - 1, argv + 1);
  if (command == "echo") return bioforage::cli::EchoMain(argc - 1, argv + 1);
  std::fprintf(stderr, "bioforage: unknown command '%s'\n%s", command.c_str(), kUsage);
  return 2;
}
