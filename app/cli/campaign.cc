// bioforage campaign SPEC --jobs J --out DIR [--shard i/n]: every run of a campaign spec, J at a
// time, each as `bioforage run` (this binary) on its own DDS domain. The logic is in
// app/campaign/campaign.cc.
#include "app/campaign/campaign.h"

#include <unistd.h>

#include <climits>
#include <string>

#include "app/cli/commands.h"

namespace bioforage::cli {

namespace {

std::string SelfExe() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  return std::string(buf, static_cast<size_t>(n));
}

}  // namespace

campaign::CommandEnv CommandEnvironment() {
  campaign::CommandEnv env;
  env.exe = SelfExe();
  env.repo_root = campaign::FindRepoRoot(env.exe, BIOFORAGE_SOURCE_DIR);
  return env;
}

int CampaignMain(int argc, char** argv) {
  return campaign::CampaignCommand(argc, argv, CommandEnvironment());
}

}  // namespace bioforage::cli
