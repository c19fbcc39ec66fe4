// Campaign specs (errors with file and line, exit 2), the enumeration of runs and their ids,
// shards, resume detection on synthetic records, and the runner itself, driven against a fake
// `bioforage run` (a shell script that copies a prepared record into the run's folder).
#include "app/campaign/campaign.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "core/config.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;
using bioforage::testing::ReadFile;
using bioforage::testing::ScratchDir;
using bioforage::testing::WriteFile;

// An arena config named `name` (the default experiment's A1 layout) in `dir`.
void WriteArena(const std::string& dir, const std::string& file, const std::string& name,
                const std::string& arena_class = "asymmetric", bool with_starts = false) {
  config::Experiment e = DefaultExperiment();
  e.mutable_arena()->set_name(name);
  e.mutable_arena()->set_arena_class(arena_class);
  if (with_starts) {
    for (int i = 0; i < 4; ++i) {
      auto* s = e.add_start();
      s->set_id(i);
      s->mutable_position()->set_x(-0.9 + 0.6 * i);
      s->mutable_position()->set_y(0.0);
    }
  }
  fs::create_directories(dir);
  WriteFile((fs::path(dir) / file).string(), ExperimentToText(e));
}

int Command(const std::vector<std::string>& args, const CommandEnv& env,
            int (*command)(int, char**, const CommandEnv&) = CampaignCommand) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return command(static_cast<int>(args.size()), argv.data(), env);
}

// Runs the campaign command on a spec text and returns its exit code and stderr.
std::pair<int, std::string> RunSpec(const ScratchDir& dir, const std::string& text) {
  const std::string spec = dir.path() + "/spec.textproto";
  WriteFile(spec, text);
  CommandEnv env;
  env.repo_root = dir.path();
  ::testing::internal::CaptureStderr();
  const int rc = Command({"campaign", spec, "--jobs", "2", "--out", dir.path() + "/out"}, env);
  return {rc, ::testing::internal::GetCapturedStderr()};
}

class SpecErrors : public ::testing::Test {
 protected:
  void SetUp() override { WriteArena(dir_.path(), "T1.textproto", "T1"); }
  std::string Spec() const { return dir_.path() + "/spec.textproto"; }
  ScratchDir dir_{"campaign-spec"};
};

TEST_F(SpecErrors, UnknownArenaExitsTwoWithFileAndLine) {
  const auto [rc, err] = RunSpec(dir_,
                                 "name: \"x\"\n"
                                 "arena: \"T1\"\n"
                                 "arena: \"A9\"\n"
                                 "robots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  EXPECT_EQ(rc, kExitBadInput);
  EXPECT_NE(err.find(Spec() + ":3: unknown arena \"A9\""), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_.path() + "/out")) << "nothing is written for a bad spec";
}

TEST_F(SpecErrors, EmptySetExitsTwoWithFileAndLine) {
  // A set written as an empty list: its own line.
  auto [rc, err] = RunSpec(dir_,
                           "arena: \"T1\"\n"
                           "robots: 3\n"
                           "sequence: \"B-Y-R-V\"\n"
                           "alpha: 1\n"
                           "seed: []\n"
                           "cycles: 5\n");
  EXPECT_EQ(rc, kExitBadInput);
  EXPECT_NE(err.find(Spec() + ":5: the spec lists no seed"), std::string::npos) << err;
  // A set left out: the end of the file, where it would go.
  std::tie(rc, err) = RunSpec(dir_, "robots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  EXPECT_EQ(rc, kExitBadInput);
  EXPECT_NE(err.find(Spec() + ":4: the spec lists no arena"), std::string::npos) << err;
  std::tie(rc, err) = RunSpec(dir_, "arena: \"T1\"\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  EXPECT_EQ(rc, kExitBadInput);
  EXPECT_NE(err.find(Spec() + ":4: the spec lists no group size"), std::string::npos) << err;
}

TEST_F(SpecErrors, BadValuesNameTheirLine) {
  const std::string base = "arena: \"T1\"\nsequence: \"B-Y-R-V\"\nseed: 1\n";  // lines 1-3
  struct Case {
    std::string tail;  // lines 4..
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"robots: 3\nrobots: 0\nalpha: 1\n", ":5: robots must be at least 1, got 0"},
      {"robots: 3\nalpha: 1\nalpha: 1.5\n", ":6: alpha must be in [0, 1], got 1.5"},
      {"robots: 3\nalpha: 1\nsequence: \"B-X-R\"\n", ":6: 'X' in sequence"},
      {"robots: 3\nalpha: 1\nsequence: \"B-Y-R-G\"\n",
       ":6: sequence B-Y-R-G names green (G) but arena T1"},
      {"robots: 3\nalpha: 1\nsequence: \"B-Y-B\"\n", ":6: sequence \"B-Y-B\" names B twice"},
      {"robots: 3\nrobots: 3\nalpha: 1\n", ":5: group size 3 is listed twice"},
      {"robots: 3\nalpha: 1\ncycles: 0\n", ":6: cycles must be at least 1"},
      {"robots: 3\nalpha: 1\nbogus: 2\n", ":6:"},
      {"robots: 300\nalpha: 1\n", ":4: run T1-r300-BYRV-a1.0-s1"},
  };
  for (const Case& c : cases) {
    const auto [rc, err] = RunSpec(dir_, base + c.tail);
    EXPECT_EQ(rc, kExitBadInput) << c.tail;
    EXPECT_NE(err.find(Spec() + c.expect), std::string::npos) << c.tail << "\n" << err;
  }
}

TEST_F(SpecErrors, BadCommandLineExitsTwo) {
  WriteFile(Spec(), "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n");
  CommandEnv env;
  env.repo_root = dir_.path();
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Command({"campaign", Spec(), "--jobs", "0", "--out", dir_.path()}, env), kExitBadInput);
  EXPECT_EQ(Command({"campaign", Spec(), "--jobs", "2"}, env), kExitBadInput);  // no --out
  EXPECT_EQ(Command({"campaign", Spec(), "--out", "x", "--shard", "2/2"}, env), kExitBadInput);
  EXPECT_EQ(Command({"campaign", "--out", "x"}, env), kExitBadInput);  // no spec
  EXPECT_EQ(Command({"campaign", dir_.path() + "/none.textproto", "--out", "x"}, env),
            kExitBadInput);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("--shard wants i/n"), std::string::npos) << err;
  EXPECT_NE(err.find("none.textproto: cannot read the file"), std::string::npos) << err;
}

TEST(Campaign, EnumerationOrderIdsAndOverrides) {
  ScratchDir dir("campaign-enum");
  WriteArena(dir.path() + "/specs", "T1.textproto", "T1", "asymmetric", /*with_starts=*/true);
  WriteArena(dir.path() + "/configs/arenas", "T2.textproto", "T2", "symmetric");  // repo root
  const std::string spec = dir.path() + "/specs/spec.textproto";
  WriteFile(spec,
            "name: \"enum\"\n"
            "arena: \"T1.textproto\"\narena: \"T2\"\n"
            "robots: [3, 4]\n"
            "sequence: \"B-Y-R-V\"\nsequence: \"b, v, y, r\"\n"
            "alpha: [1, 0.5]\n"
            "seed: [1, 2]\n"
            "cycles: 7\nmax_sim_time_s: 900\nrecord_pose_every: 10\n");
  const Campaign c = LoadCampaign(spec, dir.path());
  ASSERT_EQ(c.runs.size(), 32u);
  // arena x robots x sequence x alpha x seed, the seed varying fastest.
  const std::vector<std::string> first = {
      "T1-r3-BYRV-a1.0-s1", "T1-r3-BYRV-a1.0-s2", "T1-r3-BYRV-a0.5-s1",
      "T1-r3-BYRV-a0.5-s2", "T1-r3-BVYR-a1.0-s1", "T1-r3-BVYR-a1.0-s2",
      "T1-r3-BVYR-a0.5-s1", "T1-r3-BVYR-a0.5-s2", "T1-r4-BYRV-a1.0-s1"};
  for (size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(c.runs[i].id, first[i]);
    EXPECT_EQ(c.runs[i].index, i);
  }
  EXPECT_EQ(c.runs[16].id, "T2-r3-BYRV-a1.0-s1");
  EXPECT_EQ(c.runs[31].id, "T2-r4-BVYR-a0.5-s2");
  std::set<std::string> ids;
  for (const campaign::Run& r : c.runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), 32u);

  const campaign::Run& r = c.runs[6];  // T1, 3 robots, B-V-Y-R, alpha 0.5, seed 1
  EXPECT_EQ(r.arena, "T1");
  EXPECT_EQ(r.arena_class, "asymmetric");
  EXPECT_EQ(r.arena_file, fs::path(dir.path() + "/specs/T1.textproto").lexically_normal());
  EXPECT_EQ(r.sequence, "B-V-Y-R");
  EXPECT_EQ(r.experiment.robots(), 3);
  EXPECT_EQ(r.experiment.sequence(), "B-V-Y-R");
  EXPECT_DOUBLE_EQ(r.experiment.brain().alpha(), 0.5);
  EXPECT_EQ(r.experiment.seed(), 1u);
  EXPECT_EQ(r.experiment.cycles(), 7);
  EXPECT_DOUBLE_EQ(r.experiment.max_sim_time_s(), 900);
  EXPECT_EQ(r.experiment.timing().record_pose_every(), 10);
  EXPECT_EQ(r.experiment.start_size(), 0) << "seeds draw the start positions";
  EXPECT_EQ(c.runs[16].arena_class, "symmetric");
  EXPECT_EQ(c.runs[16].arena_file,
            fs::path(dir.path() + "/configs/arenas/T2.textproto").lexically_normal());

  // keep_start_poses keeps the arena's starts that fit the group.
  WriteFile(spec,
            "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: 1\n"
            "keep_start_poses: true\n");
  const Campaign kept = LoadCampaign(spec, dir.path());
  ASSERT_EQ(kept.runs.size(), 1u);
  EXPECT_EQ(kept.runs[0].experiment.start_size(), 3);
  EXPECT_EQ(kept.runs[0].cycles, 150);  // the spec's default
}

TEST(Campaign, TheShippedSpecsLoad) {
  const std::string root = bioforage::testing::SourceDir();
  const Campaign paper = LoadCampaign(root + "/configs/campaigns/paper.textproto", root);
  // 6 arenas x 2 group sizes x 5 sequences x 2 alphas x 10 seeds.
  ASSERT_EQ(paper.runs.size(), 1200u);
  EXPECT_EQ(paper.runs.front().id, "A1-r3-BYRV-a1.0-s1");
  EXPECT_EQ(paper.runs.back().id, "A6-r4-BYVR-a0.5-s10");
  EXPECT_EQ(paper.runs.front().cycles, 150);
  std::map<std::string, int> classes;
  for (const campaign::Run& r : paper.runs) classes[r.arena_class]++;
  EXPECT_EQ(classes["asymmetric"], 400);
  EXPECT_EQ(classes["competitive"], 400);
  EXPECT_EQ(classes["symmetric"], 400);
  const Campaign smoke = LoadCampaign(root + "/configs/campaigns/smoke.textproto", root);
  EXPECT_EQ(smoke.runs.size(), 8u);
}

TEST(Campaign, RunIdAndAlphaFormat) {
  EXPECT_EQ(RunId("A1", 3, "B-Y-R-V", 1.0, 1), "A1-r3-BYRV-a1.0-s1");
  EXPECT_EQ(RunId("my arena/2", 4, "B-V-R-Y", 0.5, 12), "my_arena_2-r4-BVRY-a0.5-s12");
  EXPECT_EQ(FormatAlpha(0.0), "0.0");
  EXPECT_EQ(FormatAlpha(0.25), "0.25");
  EXPECT_EQ(FormatAlpha(1.0 / 3.0), "0.3333333333333333");
}

TEST(Campaign, ShardsCoverEveryRunExactlyOnce) {
  for (size_t total : {0u, 1u, 7u, 32u, 1200u}) {
    for (int n : {1, 2, 3, 5, 64}) {
      std::vector<int> seen(total, 0);
      for (int i = 0; i < n; ++i) {
        for (size_t idx :
             ShardIndices(total, ParseShard(std::to_string(i) + "/" + std::to_string(n)))) {
          ASSERT_LT(idx, total);
          EXPECT_EQ(idx % static_cast<size_t>(n), static_cast<size_t>(i));
          ++seen[idx];
        }
      }
      for (size_t k = 0; k < total; ++k) EXPECT_EQ(seen[k], 1) << total << " " << n << " " << k;
    }
  }
  EXPECT_EQ(ParseShard("1/3").index, 1);
  EXPECT_EQ(ParseShard("1/3").count, 3);
  for (const char* bad : {"3/3", "-1/2", "1", "a/b", "1/0", "1/2x", ""}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
}

// A synthetic record of `run` with `cycles` Rw cycles; `end` adds the End entry.
void WriteRecord(const std::string& path, const config::Experiment& config, int cycles, bool end,
                 int cycles_completed = -1, const std::string& reason = "cycles done") {
  RecordWriter w(path);
  record::RecordEntry e;
  e.mutable_header()->set_format("bioforage-record/1");
  *e.mutable_header()->mutable_config() = config;
  e.mutable_header()->set_domain(7);
  w.Write(e);
  for (int k = 1; k <= cycles; ++k) {
    record::RecordEntry c;
    c.mutable_cycle()->set_cycle(k);
    c.mutable_cycle()->set_rw_time_s(50.0 + k);
    c.mutable_cycle()->set_space(2.0);
    for (int p = 0; p < 4; ++p) c.mutable_cycle()->add_retriever(p % config.robots());
    w.Write(c);
  }
  if (end) {
    record::RecordEntry x;
    x.mutable_end()->set_cycles_completed(cycles_completed >= 0 ? cycles_completed : cycles);
    x.mutable_end()->set_reason(reason);
    x.mutable_end()->set_wall_time_s(1.5);
    w.Write(x);
  }
}

TEST(Campaign, ResumeDetection) {
  ScratchDir dir("campaign-resume");
  WriteArena(dir.path(), "T1.textproto", "T1");
  const std::string spec = dir.path() + "/spec.textproto";
  WriteFile(spec,
            "arena: \"T1\"\nrobots: 3\nsequence: \"B-Y-R-V\"\nalpha: 1\nseed: [1, 2]\n"
            "cycles: 4\n");
  const Campaign c = LoadCampaign(spec, dir.path());
  ASSERT_EQ(c.runs.size(), 2u);
  const campaign::Run& run = c.runs[0];
  const std::string rd = dir.path() + "/run";
  fs::create_directories(rd);
  const std::string pb = rd + "/run.pb";
  EXPECT_EQ(CheckRun(rd, run), RunState::kMissing);
  WriteRecord(pb, run.experiment, 4, true);
  EXPECT_EQ(CheckRun(rd, run), RunState::kComplete);
  WriteRecord(pb, run.experiment, 2, false);  // died mid-way
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  WriteRecord(pb, run.experiment, 2, true, 2, "interrupted");
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  WriteRecord(pb, c.runs[1].experiment, 4, true);  // another run's record (seed 2)
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  // A complete record cut inside its last entry (End) is partial.
  WriteRecord(pb, run.experiment, 4, true);
  const std::string bytes = ReadFile(pb);
  WriteFile(pb, bytes.substr(0, bytes.size() - 3));
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  WriteFile(pb, "garbage that is not a record");
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
  // With max_sim_time_s, a run stopped by it is complete.
  campaign::Run limited = run;
  limited.experiment.set_max_sim_time_s(100);
  WriteRecord(pb, run.experiment, 2, true, 2, "max sim time");
  EXPECT_EQ(CheckRun(rd, limited), RunState::kComplete);
  EXPECT_EQ(CheckRun(rd, run), RunState::kPartial);
}

// ----- The runner, against a fake `bioforage run` ---------------------------------------------

struct Invocation {
  std::string id;
  int domain;
  double start;
  double end;
};

class Runner : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteArena(dir_.path(), "T1.textproto", "T1");
    spec_ = dir_.path() + "/spec.textproto";
    first_ = bioforage::testing::UniqueDomains(2);
    WriteFile(spec_,
              "name: \"fake\"\narena: \"T1\"\nrobots: [3, 4]\nsequence: \"B-Y-R-V\"\n"
              "alpha: [1, 0.5]\nseed: 1\ncycles: 3\nfirst_domain: " +
                  std::to_string(first_) + "\n");
    campaign_ = LoadCampaign(spec_, dir_.path());
    templates_ = dir_.path() + "/templates";
    fs::create_directories(templates_);
    for (const campaign::Run& r : campaign_.runs) {
      WriteRecord(templates_ + "/" + r.id + ".pb", r.experiment, 3, true);
    }
    log_ = dir_.path() + "/invocations.log";
    env_.exe = dir_.path() + "/fake-bioforage";
    env_.repo_root = dir_.path();
    // Records when it ran, sleeps, then copies the prepared record (or fails).
    WriteFile(env_.exe,
              "#!/bin/sh\n"
              "[ \"$1\" = run ] || exit 3\n"
              "out=''; domain=''; config=''\n"
              "while [ $# -gt 0 ]; do case \"$1\" in --out) out=\"$2\"; shift;;\n"
              "  --domain) domain=\"$2\"; shift;; --config) config=\"$2\"; shift;; esac; shift; "
              "done\n"
              "[ -f \"$config\" ] || exit 4\n"
              "id=$(basename \"$out\")\n"
              "T='" +
                  templates_ +
                  "'\n"
                  "start=$(date +%s.%N)\n"
                  "if [ -f \"$T/$id.sleep\" ]; then sleep $(cat \"$T/$id.sleep\"); fi\n"
                  "sleep 0.4\n"
                  "[ -f \"$T/$id.fail\" ] && exit 1\n"
                  "cp \"$T/$id.pb\" \"$out/run.pb\"\n"
                  "echo \"$id $domain $start $(date +%s.%N)\" >> '" +
                  log_ +
                  "'\n"
                  "if [ -f \"$T/$id.exit\" ]; then exit $(cat \"$T/$id.exit\"); fi\n");
    fs::permissions(env_.exe, fs::perms::owner_all);
    out_ = dir_.path() + "/out";
  }

  std::vector<Invocation> Invocations() const {
    std::vector<Invocation> out;
    std::istringstream in(ReadFile(log_));
    Invocation v;
    while (in >> v.id >> v.domain >> v.start >> v.end) out.push_back(v);
    return out;
  }

  // runs.csv as id -> fields.
  std::map<std::string, std::vector<std::string>> Csv() const {
    std::map<std::string, std::vector<std::string>> rows;
    std::istringstream in(ReadFile(out_ + "/runs.csv"));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line + "\n", RunsCsvHeader());
    while (std::getline(in, line)) {
      std::vector<std::string> fields;
      std::string field;
      bool quoted = false;
      for (char ch : line) {
        if (ch == '"') {
          quoted = !quoted;
        } else if (ch == ',' && !quoted) {
          fields.push_back(field);
          field.clear();
        } else {
          field += ch;
        }
      }
      fields.push_back(field);
      rows[fields[0]] = fields;
    }
    return rows;
  }

  int Campaign(int jobs) {
    ::testing::internal::CaptureStderr();
    const int rc =
        Command({"campaign", spec_, "--jobs", std::to_string(jobs), "--out", out_}, env_);
    stderr_ = ::testing::internal::GetCapturedStderr();
    return rc;
  }

  ScratchDir dir_{"campaign-runner"};
  std::string spec_;
  std::string templates_;
  std::string log_;
  std::string out_;
  std::string stderr_;
  int first_ = 0;  // the spec's first_domain
  campaign::Campaign campaign_;
  CommandEnv env_;
};

TEST_F(Runner, RunsEveryCombinationTwoAtATimeOnDistinctDomains) {
  ASSERT_EQ(Campaign(2), 0) << stderr_;
  const auto inv = Invocations();
  ASSERT_EQ(inv.size(), 4u) << stderr_;
  std::set<std::string> ids;
  bool overlapped = false;
  for (const Invocation& a : inv) {
    ids.insert(a.id);
    EXPECT_TRUE(a.domain == first_ || a.domain == first_ + 1) << a.domain;
    for (const Invocation& b : inv) {
      if (&a == &b) continue;
      if (a.start < b.end && b.start < a.end) {
        overlapped = true;
        EXPECT_NE(a.domain, b.domain) << a.id << " and " << b.id << " ran together";
      }
    }
  }
  EXPECT_EQ(ids.size(), 4u);
  EXPECT_TRUE(overlapped) << "two jobs should run at once";
  const auto csv = Csv();
  ASSERT_EQ(csv.size(), 4u);
  for (const campaign::Run& r : campaign_.runs) {
    ASSERT_TRUE(csv.count(r.id)) << r.id;
    const auto& f = csv.at(r.id);
    EXPECT_EQ(f[1], "T1");
    EXPECT_EQ(f[2], "asymmetric");
    EXPECT_EQ(f[3], std::to_string(r.robots));
    EXPECT_EQ(f[5], FormatAlpha(r.alpha));
    EXPECT_EQ(f[8], "ok");
    EXPECT_EQ(f[9], "3");        // cycles completed
    EXPECT_EQ(f[11], "51.000");  // mean Rw time of the first cycle (3 cycles: window 1)
    EXPECT_EQ(f[12], "53.000");  // ... of the last
    // The run's input: the arena with the run's values.
    const config::Experiment in = LoadExperiment(out_ + "/runs/" + r.id + "/input.textproto");
    EXPECT_EQ(in.robots(), r.robots);
    EXPECT_DOUBLE_EQ(in.brain().alpha(), r.alpha);
    EXPECT_EQ(in.cycles(), 3);
    EXPECT_EQ(in.seed(), 1u);
  }
  EXPECT_NE(stderr_.find("[4/4]"), std::string::npos) << "a plain line per run without a TTY";
  EXPECT_TRUE(fs::exists(out_ + "/campaign.textproto"));

  // Again: everything is complete, nothing runs; runs.csv keeps what the first session measured.
  ASSERT_EQ(Campaign(2), 0) << stderr_;
  EXPECT_EQ(Invocations().size(), 4u);
  EXPECT_NE(stderr_.find("4 already complete, 0 to run"), std::string::npos) << stderr_;
  const auto csv2 = Csv();
  for (const auto& [id, f] : csv) {
    EXPECT_EQ(csv2.at(id)[7], f[7]) << "domain of " << id;
    EXPECT_EQ(csv2.at(id)[15], f[15]) << "wall time of " << id;
    EXPECT_EQ(csv2.at(id)[17], f[17]) << "start of " << id;
    EXPECT_FALSE(f[17].empty());
  }

  // A partial record is redone from scratch; the others are kept.
  const std::string partial = out_ + "/runs/" + campaign_.runs[2].id;
  WriteRecord(partial + "/run.pb", campaign_.runs[2].experiment, 1, false);
  WriteFile(partial + "/stale.txt", "left by the dead run");
  const auto kept_mtime = fs::last_write_time(out_ + "/runs/" + campaign_.runs[0].id + "/run.pb");
  ASSERT_EQ(Campaign(2), 0) << stderr_;
  const auto again = Invocations();
  ASSERT_EQ(again.size(), 5u);
  EXPECT_EQ(again.back().id, campaign_.runs[2].id);
  EXPECT_FALSE(fs::exists(partial + "/stale.txt"));
  EXPECT_EQ(CheckRun(partial, campaign_.runs[2]), RunState::kComplete);
  EXPECT_EQ(fs::last_write_time(out_ + "/runs/" + campaign_.runs[0].id + "/run.pb"), kept_mtime);
}

TEST_F(Runner, AFailedRunExitsOne) {
  WriteFile(templates_ + "/" + campaign_.runs[1].id + ".fail", "");
  EXPECT_EQ(Campaign(1), 1) << stderr_;
  const auto csv = Csv();
  EXPECT_EQ(csv.at(campaign_.runs[1].id)[8], "failed");
  EXPECT_EQ(csv.at(campaign_.runs[1].id)[16], "1");  // its exit code
  EXPECT_EQ(csv.at(campaign_.runs[0].id)[8], "ok");
  EXPECT_EQ(csv.at(campaign_.runs[3].id)[8], "ok");
  EXPECT_EQ(csv.at(campaign_.runs[0].id)[7], std::to_string(first_));  // one job: one domain
  EXPECT_NE(stderr_.find(campaign_.runs[1].id + " failed"), std::string::npos) << stderr_;
  // The failed run is retried next time; it succeeds now.
  fs::remove(templates_ + "/" + campaign_.runs[1].id + ".fail");
  EXPECT_EQ(Campaign(1), 0) << stderr_;
  EXPECT_EQ(Invocations().size(), 4u);  // 3 the first time, the failed one now
}

TEST_F(Runner, AStopByMaxSimTimeIsASuccess) {
  WriteFile(spec_, ReadFile(spec_) + "max_sim_time_s: 100\n");
  const campaign::Run& run = campaign_.runs[1];
  config::Experiment limited = run.experiment;
  limited.set_max_sim_time_s(100);
  WriteRecord(templates_ + "/" + run.id + ".pb", limited, 2, true, 2, "max sim time");
  WriteFile(templates_ + "/" + run.id + ".exit", "3");  // what `bioforage run` exits with then
  // Another run exits 3 with a record cut short for another reason: a failure.
  const campaign::Run& cut = campaign_.runs[2];
  WriteRecord(templates_ + "/" + cut.id + ".pb", cut.experiment, 2, true, 2, "interrupted");
  WriteFile(templates_ + "/" + cut.id + ".exit", "3");
  EXPECT_EQ(Campaign(2), 1) << stderr_;
  auto csv = Csv();
  EXPECT_EQ(csv.at(run.id)[8], "max_sim_time");
  EXPECT_EQ(csv.at(run.id)[9], "2");
  EXPECT_EQ(csv.at(campaign_.runs[2].id)[8], "failed");
  EXPECT_EQ(csv.at(campaign_.runs[0].id)[8], "ok");
  // Next time only the failed run is redone, and the stopped one keeps its status.
  fs::remove(templates_ + "/" + cut.id + ".exit");
  WriteRecord(templates_ + "/" + cut.id + ".pb", cut.experiment, 3, true);
  EXPECT_EQ(Campaign(2), 0) << stderr_;
  csv = Csv();
  EXPECT_EQ(csv.at(run.id)[8], "max_sim_time");
  EXPECT_EQ(csv.at(campaign_.runs[2].id)[8], "ok");
  EXPECT_NE(stderr_.find("3 already complete, 1 to run"), std::string::npos) << stderr_;
}

TEST_F(Runner, ADomainInUseOnTheHostExitsOne) {
  const std::string lock = "/tmp/bioforage-domain-" + std::to_string(first_ + 1) + ".lock";
  const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(Campaign(2), 1);
  EXPECT_NE(stderr_.find("DDS domain " + std::to_string(first_ + 1) + " is in use"),
            std::string::npos)
      << stderr_;
  EXPECT_TRUE(Invocations().empty());
  EXPECT_EQ(Campaign(1), 0) << "one job needs only the first domain: " << stderr_;
  ::close(fd);
}

TEST_F(Runner, SigtermStopsTheRunsAndExits130) {
  for (const campaign::Run& r : campaign_.runs) WriteFile(templates_ + "/" + r.id + ".sleep", "30");
  std::thread killer([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    kill(getpid(), SIGTERM);
  });
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = Campaign(2);
  killer.join();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(rc, 130) << stderr_;
  EXPECT_LT(took, 15.0);
  EXPECT_TRUE(Invocations().empty());
  const auto csv = Csv();
  int interrupted = 0;
  for (const auto& [id, f] : csv) interrupted += f[8] == "interrupted";
  EXPECT_EQ(interrupted, 2);
  // Every process it started is gone: they held the folder's lock.
  const int fd = ::open((out_ + "/.campaign.lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  EXPECT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  ::close(fd);
}

}  // namespace
}  // namespace bioforage::campaign
