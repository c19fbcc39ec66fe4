#include "app/cli/run_flags.h"

#include "core/config.h"
#include "process/paths.h"

namespace bioforage::cli {

void AddRunFlags(flags::App& app, RunFlags* f) {
  AddConfigFlag(app, &f->config);
  f->robots_opt = app.add_option("--robots", f->robots, "Number of robots (and agents)")
                      ->type_name("N")
                      ->default_str("the config's, 4 in the default experiment");
  f->cycles_opt = app.add_option("--cycles", f->cycles, "Rw cycles to run")
                      ->type_name("K")
                      ->default_str("the config's, 5 in the default experiment");
  f->seed_opt = app.add_option("--seed", f->seed, "Random seed (start poses, noise)")
                    ->type_name("S")
                    ->check(flags::NonNegativeNumber)
                    ->default_str("the config's");
  f->alpha_opt = app.add_option("--alpha", f->alpha, "Learning rate alpha of the STM/LTM rule")
                     ->type_name("A")
                     ->default_str("the config's, 1.0 in the default experiment");
  f->sequence_opt = app.add_option("--sequence", f->sequence,
                                   "Activation sequence of the targets by colour letter")
                        ->type_name("B-Y-R-V")
                        ->default_str("the config's");
  f->max_sim_time_opt =
      app.add_option("--max-sim-time", f->max_sim_time_s,
                     "Stop after this much simulated time (s), exit 3; 0: no limit")
          ->type_name("S")
          ->check(flags::NonNegativeNumber)
          ->default_str("the config's");
  f->until_stable_opt =
      app.add_option("--until-stable", f->until_stable,
                     "End the run (exit 0, status stable) once the solution has been the same for "
                     "W Rw cycles; --cycles stays the maximum; 0: off")
          ->type_name("W")
          ->check(flags::Range(0, 1000000))
          ->default_str("the config's until_stable_cycles, 0 (off) in the default experiment");
  app.add_option("--out", f->out, "Output folder")
      ->type_name("DIR")
      ->check(flags::NonEmpty)
      ->default_str("runs/YYYYmmdd-HHMMSS-seedS");
  f->domain_opt = AddDomainFlag(app, &f->domain, "a free one in 1..99, held by a lock file");
  app.add_flag("--realtime", f->realtime,
               "Pace the world to the wall clock (default: as fast "
               "as the processes go)");
  app.add_flag("--quiet", f->quiet, "No progress line");
  app.add_flag("--view", f->view.view,
               "Live top-down window (without a display: a snapshot after every Rw)");
  app.add_option("--snapshot-every", f->view.snapshot_every,
                 "Write OUT/snapshots/cycle-K.png every K Rw cycles; 0: never")
      ->type_name("K")
      ->check(flags::NonNegativeNumber)
      ->capture_default_str();
  AddFaultFlags(app, &f->faults);
  AddRestartFlags(app, &f->restart);
  app.add_flag("--no-pictures", f->no_pictures,
               "At the end, skip the run's pictures and report.html (the closing summary stays)");
  app.add_flag("--mcap", f->mcap,
               "At the end, also write the record as OUT/run.mcap for Foxglove (docs/outputs.md)");
  app.add_flag("--stats", f->stats,
               "Each process writes its stage timings to OUT/stats/NAME.json at exit (bioforage "
               "bench reads them)");
  app.add_flag("--agent-state", f->agent_state,
               "Each agent saves its learned thresholds to OUT/agent-ID.state");
  AddNetworkFlags(app, &f->net);
  AddRunPartFlags(app, &f->parts);
  app.add_option("--executor", f->executor,
                 "dds: the world, the supervisor and each agent as processes over DDS; inproc: "
                 "the same steps in this process, no DDS (the same events.csv, faster; no faults, "
                 "--only, --secure, --peers or --domain)")
      ->type_name("dds|inproc")
      ->check(flags::IsMember({"dds", "inproc"}))
      ->capture_default_str();
  AddSecureFlags(app, &f->secure, /*identity_flag=*/false);  // each child: its own identity
  app.footer(
      "Starts the world, the supervisor and N agents over DDS (loopback; across hosts with --peers "
      "and --only, docs/deploy.md); a process that dies unasked is started again (docs/faults.md); "
      "at the end writes the run's pictures and report.html into OUT "
      "and prints a closing summary. Exit codes: 0 when "
      "K Rw cycles are done or the solution was stable for W, 1 a process failed (or kept "
      "crashing), 2 bad input (also a process refusing its input, e.g. its credentials), 3 "
      "stopped at --max-sim-time first, "
      "130 interrupted (SIGINT), 143 terminated (SIGTERM).");
}

// The experiment of --config with the command line's overrides, validated (--resume: the run's).
config::Experiment ExperimentFromFlags(const RunFlags& f) {
  if (f.restart.resume_opt->count() > 0) {
    bool others = !f.config.empty() || !f.out.empty() || f.executor != "dds";
    for (const flags::Option* o : {f.robots_opt, f.cycles_opt, f.seed_opt, f.alpha_opt,
                                   f.sequence_opt, f.max_sim_time_opt, f.until_stable_opt}) {
      others = others || o->count() > 0;
    }
    return ResumedExperiment(f.restart.resume, others);
  }
  config::Experiment cfg = LoadConfigOrDefault(f.config);
  if (f.robots_opt->count() > 0) {
    cfg.set_robots(f.robots);
    // Explicit starts for robots that no longer exist would be invalid.
    auto* starts = cfg.mutable_start();
    for (int i = starts->size() - 1; i >= 0; --i) {
      if (starts->Get(i).id() >= cfg.robots()) starts->DeleteSubrange(i, 1);
    }
  }
  if (f.cycles_opt->count() > 0) cfg.set_cycles(f.cycles);
  if (f.seed_opt->count() > 0) cfg.set_seed(static_cast<uint64_t>(f.seed));
  if (f.alpha_opt->count() > 0) cfg.mutable_brain()->set_alpha(f.alpha);
  if (f.sequence_opt->count() > 0) cfg.set_sequence(f.sequence);
  if (f.max_sim_time_opt->count() > 0) cfg.set_max_sim_time_s(f.max_sim_time_s);
  if (f.until_stable_opt->count() > 0) cfg.set_until_stable_cycles(f.until_stable);
  ValidateExperiment(cfg, "command line");
  return cfg;
}

// What the one-process executor cannot do: exit 2, naming the flag and why.
void CheckInprocFlags(const RunFlags& flags) {
  auto refuse = [](const std::string& flag, const std::string& why) {
    throw UsageError(flag + " needs the processes (--executor dds): " + why);
  };
  const FaultFlags& f = flags.faults;
  if (!f.spec.empty() || !f.file.empty() || !f.chaos.empty() || !f.kill_agent.empty()) {
    refuse("--faults/--faults-file/--chaos/--kill-agent",
           "a fault kills and restarts processes, and --executor inproc runs none");
  }
  if (flags.parts.only_opt->count() > 0 || flags.parts.ids_opt->count() > 0) {
    refuse("--only/--ids", "a part of a run on this host joins the others over DDS");
  }
  if (flags.secure.enabled())
    refuse("--secure", "DDS Security protects DDS traffic; there is none");
  if (flags.net.given())
    refuse("--peers/--interface", "they say where DDS traffic goes; there is none");
  if (flags.domain_opt->count() > 0) refuse("--domain", "no DDS domain is joined");
}

}  // namespace bioforage::cli
