// bioforage campaign SPEC --out DIR [--jobs J] [--shard i/n]: every run of a campaign spec, J at
// a time, each as `bioforage run` (this binary) on its own DDS domain. The logic is in
// app/campaign/ (command.cc: the flags; runner.cc: the runs).
#include <filesystem>
#include <string>

#include "app/campaign/command.h"
#include "app/cli/commands.h"
#include "process/paths.h"

namespace bioforage::cli {

// What `campaign` and `report` find on this machine: this binary, the data folder, the Python
// found when bioforage was configured.
campaign::CommandEnv CommandEnvironment() {
  campaign::CommandEnv env;
  std::error_code ec;
  env.exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  env.data_dir = DataDir();
  env.python = DefaultPython();
  return env;
}

int CampaignMain(int argc, char** argv) {
  return campaign::CampaignCommand(argc, argv, CommandEnvironment());
}

}  // namespace bioforage::cli
