// bioforage bench: how fast a lockstep run goes on this machine against the floor under it, all
// measured in the same invocation (it prints figures and asserts nothing; docs/performance.md):
//   1. the bare DDS round trip of a tick between two processes (bench_pingpong: our transport,
//      config, topics, QoS and a frame of the camera's size);
//   2. a lockstep `bioforage run --stats` per team (configs/bench/teamN.textproto), over DDS and
//      with the one-process executor (--executor inproc): ticks/s, us per tick, ratio to the
//      round trip, real-time factor, launch-to-first-tick, and the stage timings
//      (OUT/stats/NAME.json, docs/outputs.md);
//   3. two 4-robot runs at once (what --jobs 2 does), with each executor, projected over the
//      paper's campaign spec.
//
// Reads / writes nothing on DDS itself; its children do (see their headers).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/campaign/spec.h"
#include "app/cli/bench_long.h"
#include "app/cli/commands.h"
#include "core/util/atomic_file.h"
#include "core/util/clock.h"
#include "core/util/stage_stats.h"
#include "process/child.h"
#include "process/domain_lock.h"
#include "process/flags.h"
#include "process/paths.h"
#include "process/signals.h"

namespace bioforage::cli {
namespace {

using nlohmann::json;
using std::chrono::seconds;

struct BenchFlags {
  std::vector<int> teams = {4, 16, 64};
  int cycles = 0;          // 0: each config's own
  std::string config_dir;  // default DataDir()/bench
  std::string campaign;    // default DataDir()/campaigns/paper.textproto
  std::string out;         // default a fresh folder under /tmp
  std::string json_path;
  int rtt_count = 2000;
  int jobs = 2;
  bool no_probe = false;
  bool keep = false;
  bool long_run = false;  // --long: app/cli/bench_long.h instead
  bool secure = false;    // each team also with DDS Security (credentials in OUT/certs)
};

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("bench: cannot read " + path);
  return json::parse(in);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A child's options: its output into `log`, stopped if the bench dies.
ChildOptions LoggedTo(const std::string& log) {
  ChildOptions options;
  options.log = log;
  options.truncate_log = true;
  options.die_with_parent = true;
  return options;
}

// The figures of a bench_pingpong ping's log ("rtt_us MEDIAN p10 P10 p90 P90 n N bytes B").
json ReadRoundTrip(const std::string& log) {
  const std::string text = ReadText(log);
  const size_t at = text.find("rtt_us ");
  double median = 0, p10 = 0, p90 = 0;
  size_t n = 0, bytes = 0;
  if (at == std::string::npos ||
      std::sscanf(text.c_str() + at, "rtt_us %lf p10 %lf p90 %lf n %zu bytes %zu", &median, &p10,
                  &p90, &n, &bytes) != 5) {
    throw std::runtime_error("bench: no round trip in " + log);
  }
  return {{"median_us", median},
          {"p10_us", p10},
          {"p90_us", p90},
          {"count", n},
          {"frame_bytes", bytes}};
}

// 1. The round trip: bench_pingpong pong(s) and ping on `domain`; with `agents` > 1, the DDS
// floor of a tick of that team (ping writes every robot's frame and waits for every pong).
json MeasureRoundTrip(int count, int domain, const std::string& dir, int agents = 1) {
  const std::string exe = ExecutableDir() + "/bench_pingpong";
  const std::string d = std::to_string(domain);
  const std::string tag = agents > 1 ? "-" + std::to_string(agents) : "";
  std::vector<Child> pongs;
  for (int i = 0; i < agents; ++i) {
    pongs.push_back(Child::Spawn({exe, "pong", "--domain", d, "--id", std::to_string(i)},
                                 LoggedTo(dir + "/pong" + tag + ".log")));
  }
  Child ping = Child::Spawn({exe, "ping", "--domain", d, "--count", std::to_string(count),
                             "--agents", std::to_string(agents)},
                            LoggedTo(dir + "/ping" + tag + ".log"));
  if (!ping.Wait(seconds(120)) || ping.exit_code() != kExitOk) {
    throw std::runtime_error("bench: bench_pingpong failed; see " + dir + "/ping" + tag + ".log");
  }
  for (Child& p : pongs) p.Wait(seconds(5));
  return ReadRoundTrip(dir + "/ping" + tag + ".log");
}

// The executors a team runs with (bioforage run --executor).
constexpr const char* kDds = "dds";
constexpr const char* kInproc = "inproc";

// Starts `bioforage run --stats` of `config` into `out` on `domain` (`cycles` > 0 overrides the
// config's), with DDS Security if `secure_dir` (a `bioforage certs` folder) is not empty; with
// `executor` inproc in one process (no domain).
Child StartRun(const std::string& config, const std::string& out, int domain, int cycles,
               const std::string& secure_dir = "", const std::string& executor = kDds) {
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  std::vector<std::string> args = {ExecutableDir() + "/bioforage",
                                   "run",
                                   "--config",
                                   config,
                                   "--quiet",
                                   "--no-pictures",
                                   "--stats",
                                   "--out",
                                   out};
  if (executor == kInproc) {
    args.insert(args.end(), {"--executor", kInproc});
  } else {
    args.insert(args.end(), {"--domain", std::to_string(domain)});
  }
  if (cycles > 0) args.insert(args.end(), {"--cycles", std::to_string(cycles)});
  if (!secure_dir.empty()) args.insert(args.end(), {"--secure", secure_dir});
  return Child::Spawn(args, LoggedTo(out + ".log"));
}

// Per-tick microseconds of each stage in a node's stats file, over `ticks`.
json StagesPerTick(const json& stats, double ticks) {
  json out = json::object();
  for (const auto& [name, s] : stats.at("stages").items()) {
    out[name] = 1e6 * s.at("s").get<double>() / std::max(1.0, ticks);
  }
  return out;
}

// The agent's stages, timed in every agent (a one-process run adds up all of them).
bool IsAgentStage(const std::string& name) { return name == "perception" || name == "network"; }

// The figures of one finished run folder (world and agent stats, summary), launched at
// launch_unix_s: the world's OUT/stats/world.json and the agents' agent-N.json over DDS, or the
// one-process run's inproc.json (its agent stages summed over the robots).
json TeamFigures(const std::string& out, double launch_unix_s, double rtt_us) {
  const bool inproc = std::filesystem::exists(out + "/stats/inproc.json");
  const json world = ReadJson(out + (inproc ? "/stats/inproc.json" : "/stats/world.json"));
  const double ticks = world.at("ticks").get<double>();
  const double loop_s = world.at("loop_s").get<double>();
  const double tick_us = 1e6 * loop_s / std::max(1.0, ticks);
  const int robots = world.at("robots").get<int>();
  json team = {{"robots", robots},
               {"executor", inproc ? kInproc : kDds},
               {"ticks", ticks},
               {"loop_s", loop_s},
               {"ticks_per_s", ticks / std::max(1e-9, loop_s)},
               {"tick_us", tick_us},
               {"ratio_to_rtt", tick_us / std::max(1e-9, rtt_us)},
               {"realtime_factor", world.at("sim_time_s").get<double>() / std::max(1e-9, loop_s)},
               {"startup_s", world.at("first_tick_unix_s").get<double>() - launch_unix_s}};
  json world_stages = json::object();
  json agent = json::object();
  if (inproc) {
    const json stages = StagesPerTick(world, ticks);  // kept: items() refers into it
    for (const auto& [name, us] : stages.items()) {
      if (IsAgentStage(name)) {
        agent[name] = us.get<double>() / std::max(1, robots);
      } else {
        world_stages[name] = us;
      }
    }
  } else {
    world_stages = StagesPerTick(world, ticks);
    int agents = 0;
    for (int r = 0; r < robots; ++r) {
      const std::string path = out + "/stats/agent-" + std::to_string(r) + ".json";
      if (!std::filesystem::exists(path)) continue;
      const json a = ReadJson(path);
      const json stages = StagesPerTick(a, a.at("frames").get<double>());
      for (const auto& [name, us] : stages.items()) {
        agent[name] = agent.value(name, 0.0) + us.get<double>();
      }
      ++agents;
    }
    for (auto& [name, us] : agent.items()) us = us.get<double>() / std::max(1, agents);
  }
  team["stages"] = {{"world", world_stages}, {"agent_mean", agent}};
  const std::string summary = out + "/summary.json";
  if (std::filesystem::exists(summary)) {
    team["cycles"] = ReadJson(summary).value("cycles_completed", 0);
  }
  return team;
}

// 2. One team: its run (secure with the credentials in secure_dir unless empty), waited for (at
// most 4 minutes), and its figures.
json RunTeam(int robots, const BenchFlags& f, int domain, const std::string& dir, double rtt_us,
             const std::string& secure_dir = "", const std::string& executor = kDds) {
  const std::string config = f.config_dir + "/team" + std::to_string(robots) + ".textproto";
  if (!std::filesystem::exists(config))
    throw UsageError("--teams " + std::to_string(robots) + ": no bench config " + config);
  const std::string out = dir + "/team" + std::to_string(robots) +
                          (secure_dir.empty() ? "" : "-secure") +
                          (executor == kInproc ? "-inproc" : "");
  const double launch = stats::WallNow();
  Child run = StartRun(config, out, domain, f.cycles, secure_dir, executor);
  if (!run.Wait(seconds(240))) {
    run.Stop(seconds(5));
    throw std::runtime_error("bench: the " + std::to_string(robots) + "-robot run took over 4 " +
                             "minutes; see " + out + ".log");
  }
  const int code = run.exit_code();
  if (code != kExitOk && code != kExitMaxSimTime) {
    throw std::runtime_error("bench: the " + std::to_string(robots) + "-robot run failed (" +
                             DescribeStatus(run.status()) + "); see " + out + ".log");
  }
  json team = TeamFigures(out, launch, rtt_us);
  team["config"] = config;
  team["secure"] = !secure_dir.empty();
  return team;
}

// 3. Two runs of the 4-robot config at once with `executor`: wall seconds per Rw and start-up,
// as --jobs 2 sees them; then the paper's campaign from its spec.
json ProjectCampaign(const BenchFlags& f, int domain, const std::string& dir,
                     const std::string& executor) {
  const std::string config = f.config_dir + "/team4.textproto";
  std::vector<Child> runs;
  std::vector<double> launch;
  const std::string prefix = dir + "/jobs-" + executor + "-";
  for (int j = 0; j < f.jobs; ++j) {
    launch.push_back(stats::WallNow());
    runs.push_back(StartRun(config, prefix + std::to_string(j), domain + j, 0, "", executor));
  }
  std::vector<Child*> pending;
  for (Child& r : runs) pending.push_back(&r);
  std::vector<double> wall(f.jobs, 0.0);
  for (int left = f.jobs; left > 0;) {
    const int j = WaitForAny(pending, seconds(240));
    if (j < 0) throw std::runtime_error("bench: the --jobs probe runs took over 4 minutes");
    wall[j] = stats::WallNow() - launch[j];
    --left;
  }
  double s_per_rw = 0, overhead_s = 0;
  for (int j = 0; j < f.jobs; ++j) {
    if (runs[j].exit_code() != kExitOk) {
      throw std::runtime_error("bench: the --jobs probe run " + std::to_string(j) + " failed");
    }
    const json team = TeamFigures(prefix + std::to_string(j), launch[j], 1.0);
    s_per_rw += team.at("loop_s").get<double>() / std::max(1, team.value("cycles", 1)) / f.jobs;
    overhead_s += (wall[j] - team.at("loop_s").get<double>()) / f.jobs;  // start-up and stop
  }
  const campaign::Campaign c = campaign::LoadCampaign(f.campaign, DataDir());
  long long cycles = 0;
  for (const campaign::Run& r : c.runs) cycles += r.cycles;
  // Each run: its start-up, its cycles at the measured wall time per Rw; `jobs` at a time.
  const double hours =
      (static_cast<double>(c.runs.size()) * overhead_s + static_cast<double>(cycles) * s_per_rw) /
      f.jobs / 3600.0;
  return {{"spec", f.campaign},       {"executor", executor},    {"runs", c.runs.size()},
          {"rw_cycles", cycles},      {"jobs", f.jobs},          {"s_per_rw", s_per_rw},
          {"overhead_s", overhead_s}, {"projected_hours", hours}};
}

void PrintTable(const json& result) {
  const json& rtt = result.at("rtt");
  std::printf(
      "DDS round trip (bench_pingpong, %d-byte frame + command, two processes): median %.1f us "
      "(p10 %.1f, p90 %.1f; %d trips)\n\n",
      rtt.at("frame_bytes").get<int>(), rtt.at("median_us").get<double>(),
      rtt.at("p10_us").get<double>(), rtt.at("p90_us").get<double>(), rtt.at("count").get<int>());
  std::printf("%6s %8s %9s %9s %7s %9s %9s %7s %9s %7s\n", "robots", "executor", "ticks/s",
              "us/tick", "x RTT", "x realtm", "startup s", "dds", "floor us", "x floor");
  for (const json& t : result.at("teams")) {
    const bool inproc = t.value("executor", kDds) == std::string(kInproc);
    std::printf("%6d %8s %9.0f %9.0f %7.1f %9.1f %9.2f %7s", t.at("robots").get<int>(),
                inproc ? kInproc : kDds, t.at("ticks_per_s").get<double>(),
                t.at("tick_us").get<double>(), t.at("ratio_to_rtt").get<double>(),
                t.at("realtime_factor").get<double>(), t.at("startup_s").get<double>(),
                inproc                     ? "none"
                : t.value("secure", false) ? "secure"
                                           : "plain");
    if (t.contains("floor_us")) {
      std::printf(" %9.0f %7.1f", t.at("floor_us").get<double>(),
                  t.at("ratio_to_floor").get<double>());
    }
    std::printf("\n");
  }
  std::printf(
      "(floor: the DDS-only tick of that team, bench_pingpong --agents N: every robot's frame "
      "out, every agent's command back, no physics, camera or brain)\n");
  std::printf("\nStages, us per tick (world: the whole team; agent: one agent, the mean)\n");
  for (const json& t : result.at("teams")) {
    std::printf("%3d robots %s%s  world:", t.at("robots").get<int>(),
                t.value("executor", kDds).c_str(), t.value("secure", false) ? " (secure)" : "");
    for (const auto& [name, us] : t.at("stages").at("world").items()) {
      std::printf(" %s %.0f", name.c_str(), us.get<double>());
    }
    std::printf("\n            agent:");
    for (const auto& [name, us] : t.at("stages").at("agent_mean").items()) {
      std::printf(" %s %.1f", name.c_str(), us.get<double>());
    }
    std::printf("\n");
  }
  for (const char* key : {"campaign", "campaign_inproc"}) {
    if (!result.contains(key)) continue;
    const json& c = result.at(key);
    std::printf(
        "\nPaper campaign (%s), --executor %s: %d runs, %lld Rw; at --jobs %d, measured %.2f s "
        "per Rw and %.1f s start-up + stop per run (%d 4-robot runs at once): %.2f hours\n",
        c.at("spec").get<std::string>().c_str(), c.value("executor", kDds).c_str(),
        c.at("runs").get<int>(), c.at("rw_cycles").get<long long>(), c.at("jobs").get<int>(),
        c.at("s_per_rw").get<double>(), c.at("overhead_s").get<double>(), c.at("jobs").get<int>(),
        c.at("projected_hours").get<double>());
  }
  std::fflush(stdout);
}

void AddBenchFlags(flags::App& app, BenchFlags* f) {
  app.add_option("--teams", f->teams, "Team sizes to run, each from configs/bench/teamN.textproto")
      ->type_name("N,...")
      ->delimiter(',')
      ->check(flags::PositiveNumber)
      ->default_str("4,16,64");
  app.add_option("--cycles", f->cycles,
                 "Rw cycles of each team's run (its simulated time stays capped by the config's "
                 "max_sim_time_s)")
      ->type_name("N")
      ->check(flags::PositiveNumber)
      ->default_str("each config's cycles");
  app.add_option("--configs", f->config_dir, "Folder of the teamN.textproto configs")
      ->type_name("DIR")
      ->default_str("DATA/bench");
  app.add_option("--campaign", f->campaign, "Campaign spec to project the duration of")
      ->type_name("SPEC")
      ->default_str("DATA/campaigns/paper.textproto");
  app.add_option("--rtt-count", f->rtt_count, "Round trips measured")
      ->type_name("N")
      ->check(flags::Range(10, 1000000))
      ->capture_default_str();
  app.add_option("--jobs", f->jobs, "Concurrent runs of the campaign projection")
      ->type_name("J")
      ->check(flags::Range(1, 8))
      ->capture_default_str();
  app.add_flag("--no-projection", f->no_probe, "Skip the --jobs runs and the campaign projection");
  app.add_option("--out", f->out, "Folder for the runs' outputs and logs")
      ->type_name("DIR")
      ->default_str("a fresh /tmp/bioforage-bench-XXXXXX, removed unless --keep");
  app.add_flag("--keep", f->keep, "Keep the --out folder");
  app.add_flag("--long", f->long_run,
               "Instead: one long run of the default experiment (--cycles, default 10,000): the "
               "cost per tick of cycles N/10+1..2N/10 and 9N/10+1..N and their ratio, each "
               "process's peak RSS, the output sizes (--out: the run's folder, kept)");
  app.add_flag("--secure", f->secure,
               "Also run each team with DDS Security (`bioforage certs OUT/certs`, `bioforage run "
               "--secure`; docs/deploy.md), its figures beside the plain run's");
  app.add_option("--json", f->json_path, "Also write the figures as JSON to FILE")
      ->type_name("FILE");
  // --long (the long-run soak, app/cli/bench_long.h) is wired in here by its own flag.
}

// For --secure: `bioforage certs OUT/certs` for the largest team; returns the folder.
std::string MakeCredentials(const BenchFlags& f) {
  const std::string dir = f.out + "/certs";
  const int robots = *std::max_element(f.teams.begin(), f.teams.end());
  Child certs = Child::Spawn(
      {ExecutableDir() + "/bioforage", "certs", dir, "--robots", std::to_string(robots)},
      LoggedTo(dir + ".log"));
  if (!certs.Wait(seconds(120)) || certs.exit_code() != kExitOk) {
    certs.Stop(seconds(5));
    throw std::runtime_error("bench: bioforage certs failed; see " + dir + ".log");
  }
  return dir;
}

int Bench(BenchFlags f) {
  if (f.config_dir.empty()) f.config_dir = DataDir() + "/bench";
  if (f.campaign.empty()) f.campaign = DataDir() + "/campaigns/paper.textproto";
  bool remove = false;
  if (f.out.empty()) {
    char tmpl[] = "/tmp/bioforage-bench-XXXXXX";
    if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("bench: cannot create a /tmp folder");
    f.out = tmpl;
    remove = !f.keep;
  }
  std::filesystem::create_directories(f.out);
  const DomainLock domains = DomainLock::TakeConsecutive(std::max(2, 1 + f.jobs), 1, 99);
  const double t0 = NowSeconds();
  json result;
  result["rtt"] = MeasureRoundTrip(f.rtt_count, domains.first(), f.out);
  const double rtt_us = result["rtt"]["median_us"];
  result["rtt_us"] = rtt_us;
  result["teams"] = json::array();
  const std::string certs = f.secure ? MakeCredentials(f) : "";
  for (int n : f.teams) {
    if (StopRequested()) return ExitCodeForSignal(StopSignal());
    spdlog::info("bench: {} robots", n);
    json team = RunTeam(n, f, domains.first() + 1, f.out, rtt_us);
    // The floor of this team's tick: DDS alone, n pongs (500 ticks after 200 warm-up).
    const double floor_us =
        MeasureRoundTrip(500, domains.first(), f.out, n).at("median_us").get<double>();
    team["floor_us"] = floor_us;
    team["ratio_to_floor"] = team.at("tick_us").get<double>() / std::max(1e-9, floor_us);
    result["teams"].push_back(team);
    if (StopRequested()) break;
    spdlog::info("bench: {} robots in one process (--executor inproc)", n);
    result["teams"].push_back(RunTeam(n, f, 0, f.out, rtt_us, "", kInproc));
    if (certs.empty() || StopRequested()) continue;
    spdlog::info("bench: {} robots, DDS Security", n);
    result["teams"].push_back(RunTeam(n, f, domains.first() + 1, f.out, rtt_us, certs));
  }
  if (!f.no_probe && !StopRequested()) {
    spdlog::info("bench: {} runs at once, for the campaign projection", f.jobs);
    result["campaign"] = ProjectCampaign(f, domains.first() + 1, f.out, kDds);
    result["campaign_inproc"] = ProjectCampaign(f, 0, f.out, kInproc);
  }
  result["bench_s"] = NowSeconds() - t0;
  PrintTable(result);
  std::printf("(bench took %.0f s; outputs in %s)\n", result["bench_s"].get<double>(),
              remove ? "a removed temporary folder" : f.out.c_str());
  if (!f.json_path.empty()) WriteFileAtomically(f.json_path, result.dump(1) + "\n");
  if (remove) std::filesystem::remove_all(f.out);
  return kExitOk;
}

}  // namespace

int BenchMain(int argc, char** argv) {
  flags::App app(
      "bioforage bench: the DDS round trip, then lockstep runs of growing teams with their "
      "stage timings, and the paper campaign's projected duration (prints; asserts nothing)",
      "bioforage bench");
  CommonFlags common;
  AddCommonFlags(app, "bioforage bench", &common);
  BenchFlags flags;
  AddBenchFlags(app, &flags);
  InstallStopHandlers();
  return RunApp(app, common, argc, argv, [&] {
    if (!flags.long_run) return Bench(flags);
    LongBenchOptions o;
    if (flags.cycles > 0) o.cycles = flags.cycles;
    o.out = flags.out;
    return RunLongBenchCommand(o);
  });
}

}  // namespace bioforage::cli
