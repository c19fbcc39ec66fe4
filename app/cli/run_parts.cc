#include "app/cli/run_parts.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>

#include "core/exit_codes.h"
#include "process/flags.h"

namespace bioforage::cli {
namespace {

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string JoinIds(const std::vector<int>& ids, const char* sep) {
  std::string out;
  for (size_t i = 0; i < ids.size(); ++i) out += (i ? sep : "") + std::to_string(ids[i]);
  return out;
}

std::vector<int> ParseIds(const std::string& text, int robots) {
  std::vector<int> ids;
  for (const std::string& item : Split(text)) {
    size_t used = 0;
    int id = -1;
    try {
      id = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || id < 0 || id >= robots) {
      throw UsageError("--ids " + text + ": '" + item + "' is not a robot id in 0.." +
                       std::to_string(robots - 1));
    }
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  }
  if (ids.empty()) throw UsageError("--ids '" + text + "': no robot id");
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace

void AddRunPartFlags(flags::App& app, RunPartFlags* f) {
  f->only_opt = app.add_option("--only", f->only,
                               "Start only these parts of the run on this host (a run split "
                               "across hosts, docs/deploy.md): world, supervisor, agents")
                    ->type_name("PART[,PART...]")
                    ->default_str("all three");
  f->ids_opt = app.add_option("--ids", f->ids, "With --only agents: the agent ids this host runs")
                   ->type_name("ID[,ID...]")
                   ->default_str("every robot");
}

RunParts ResolveRunParts(const RunPartFlags& f, int robots, bool domain_given) {
  RunParts parts;
  const bool only = f.only_opt != nullptr && f.only_opt->count() > 0;
  const bool ids = f.ids_opt != nullptr && f.ids_opt->count() > 0;
  bool agents = true;
  if (only) {
    parts = RunParts{false, false, {}, false};
    agents = false;
    const std::vector<std::string> names = Split(f.only);
    if (names.empty())
      throw UsageError("--only '" + f.only + "': name world, supervisor or agents");
    for (const std::string& n : names) {
      if (n == "world") {
        parts.world = true;
      } else if (n == "supervisor") {
        parts.supervisor = true;
      } else if (n == "agents" || n == "agent") {
        agents = true;
      } else {
        throw UsageError("--only " + f.only + ": no part '" + n +
                         "' (the parts: world, supervisor, agents)");
      }
    }
  }
  if (ids && (!only || !agents)) throw UsageError("--ids " + f.ids + " needs --only agents");
  if (agents) {
    if (ids) {
      parts.agents = ParseIds(f.ids, robots);
    } else {
      for (int r = 0; r < robots; ++r) parts.agents.push_back(r);
    }
  }
  if (only && !parts.world && !domain_given) {
    throw UsageError("--only " + f.only +
                     " without the world needs --domain D (the domain the world's host printed)");
  }
  return parts;
}

std::string RunParts::Describe() const {
  if (whole) return "the whole run";
  std::vector<std::string> names;
  if (world) names.push_back("world");
  if (supervisor) names.push_back("supervisor");
  if (!agents.empty()) names.push_back("agents " + JoinIds(agents, ", "));
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

std::string OtherHostsHint(const RunParts& parts, int robots, int domain, const NetworkFlags& net) {
  if (parts.whole) return "";
  std::vector<std::string> missing;
  if (!parts.world) missing.push_back("world");
  if (!parts.supervisor) missing.push_back("supervisor");
  std::vector<int> ids;
  for (int r = 0; r < robots; ++r) {
    if (std::find(parts.agents.begin(), parts.agents.end(), r) == parts.agents.end()) {
      ids.push_back(r);
    }
  }
  if (missing.empty() && ids.empty()) return "";
  std::string only;
  for (const std::string& m : missing) only += (only.empty() ? "" : ",") + m;
  if (!ids.empty())
    only += std::string(only.empty() ? "" : ",") + "agents --ids " + JoinIds(ids, ",");
  const std::string peers =
      net.resolved.own_address.empty() ? "THIS_HOST" : net.resolved.own_address;
  return "bioforage run --only " + only + " --domain " + std::to_string(domain) + " --peers " +
         peers + (net.resolved.peers.empty() ? "" : ",...");
}

PartFollower::PartFollower(RunParts parts, const NetworkFlags& net, int domain, int robots)
    : parts_(std::move(parts)),
      net_(net),
      domain_(domain),
      robots_(robots),
      waiting_("world", domain, net) {}

void PartFollower::LogStart() const {
  if (net_.given()) spdlog::info("network: peers {}", net_.Describe());
  if (parts_.whole) return;
  spdlog::info("this host runs {} of the run on domain {}", parts_.Describe(), domain_);
  const std::string hint = OtherHostsHint(parts_, robots_, domain_, net_);
  if (parts_.world && !hint.empty()) spdlog::info("on the other hosts: {}", hint);
}

void PartFollower::PollWaiting(bool run_seen, double now_s) {
  if (!parts_.world && !run_seen) waiting_.Poll(now_s);
}

int PartFollower::OnEnded(int code, size_t processes) {
  // Bad input (a --peers list that reached no world, a refused agent id) wins over a failure.
  if (code == kExitBadInput || (code != kExitOk && result_ == kExitOk)) {
    result_ = code == kExitBadInput ? kExitBadInput : kExitFailure;
  }
  if (++ended_ < processes) return -1;
  spdlog::info("{}: every process of this part has ended", parts_.Describe());
  return result_;
}

}  // namespace bioforage::cli
