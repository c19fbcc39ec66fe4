// The pure half of the Slurm campaigns (app/campaign/slurm.h): the batch script, array ranges,
// time limits, the shard folders a report merges, shard states in words; and the remote
// progress line (app/campaign/progress.h).
#include "app/campaign/slurm.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "app/campaign/progress.h"
#include "app/runs/runs.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign {
namespace {

namespace fs = std::filesystem;

TEST(SlurmTest, ArrayRangeJoinsConsecutiveTasks) {
  EXPECT_EQ(ArrayRange({0, 1, 2, 3, 5, 7, 8}), "0-3,5,7-8");
  EXPECT_EQ(ArrayRange({3, 1}), "1,3");
  EXPECT_EQ(ArrayRange({4}), "4");
  EXPECT_EQ(ArrayRange({2, 2, 1}), "1-2");
}

TEST(SlurmTest, TimeLimitsInSlurmsFormats) {
  for (const char* t : {"30", "30:00", "1:30:00", "2-0", "2-12:00", "2-12:00:00"}) {
    EXPECT_TRUE(IsSlurmTime(t)) << t;
  }
  for (const char* t : {"", "1h", "1:2:3:4", "-5", "2-", "a:00"}) {
    EXPECT_FALSE(IsSlurmTime(t)) << t;
  }
}

TEST(SlurmTest, ShellQuoteSurvivesQuotes) {
  EXPECT_EQ(ShellQuote("/a b/c"), "'/a b/c'");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
}

TEST(SlurmTest, BatchScriptRunsOneShardATaskAndRecordsItsExit) {
  BatchScriptInput in;
  in.job_name = "bioforage-smoke";
  in.exe = "/opt/bioforage/bin/bioforage";
  in.spec = "/home/u/smoke.textproto";
  in.out_dir = "/scratch/D";
  in.shards = 4;
  in.jobs = 2;
  in.first_domain = 100;
  in.partition = "short";
  in.time = "1:00:00";
  const std::string s = BatchScript(in);
  EXPECT_EQ(s.rfind("#!/bin/sh\n", 0), 0u);
  for (const char* line :
       {"#SBATCH --job-name=bioforage-smoke\n", "#SBATCH --array=0-3\n",
        "#SBATCH --output=/scratch/D/slurm/shard-%a.log\n", "#SBATCH --cpus-per-task=2\n",
        "#SBATCH --partition=short\n", "#SBATCH --time=1:00:00\n",
        // 100..232 holds 66 blocks of two domains: 132 of them.
        "first=$((100 + (i * 2) % 132))\n",
        "'/opt/bioforage/bin/bioforage' campaign '/home/u/smoke.textproto' --shard \"$i/4\" "
        "--out '/scratch/D'/shards/\"$i\" --jobs 2 --first-domain \"$first\"\n",
        "exit_file='/scratch/D/slurm'/shard-\"$i\".exit\n"}) {
    EXPECT_NE(s.find(line), std::string::npos) << line << "\nin:\n" << s;
  }
  in.partition.clear();
  in.time.clear();
  const std::string plain = BatchScript(in);
  EXPECT_EQ(plain.find("--partition"), std::string::npos);
  EXPECT_EQ(plain.find("--time"), std::string::npos);
}

TEST(SlurmTest, ShardFoldersAreTheNumberedOnesWithRuns) {
  testing::ScratchDir dir("slurm-shards");
  const fs::path out = dir.path();
  for (const char* d :
       {"shards/0/runs", "shards/2/runs", "shards/10/runs", "shards/x/runs", "shards/3"}) {
    fs::create_directories(out / d);
  }
  EXPECT_EQ(ShardFolders(out.string()),
            (std::vector<std::string>{(out / "shards/0").string(), (out / "shards/2").string(),
                                      (out / "shards/10").string()}));
  EXPECT_TRUE(ShardFolders((out / "shards/0").string()).empty());
  EXPECT_EQ(ShardDir("/D", 3), "/D/shards/3");
  EXPECT_EQ(ShardLog("/D", 3), "/D/slurm/shard-3.log");
}

TEST(SlurmTest, DescribeShardSaysWhereItStandsAndWhereTheLogIs) {
  ShardState s;
  s.index = 1;
  s.runs = 4;
  s.done = 3;
  s.submitted = true;
  s.queue = "RUNNING";
  EXPECT_EQ(DescribeShard(s, "/D"), "shard 1: 3/4 runs done, RUNNING");
  s.queue.clear();
  s.exit_code = 1;
  s.failed = 1;
  EXPECT_EQ(DescribeShard(s, "/D"),
            "shard 1: 3/4 runs done, 1 failed, failed (exit 1); see /D/slurm/shard-1.log");
  s.exit_code = -1;
  s.failed = 0;
  EXPECT_NE(DescribeShard(s, "/D").find("ended without finishing"), std::string::npos);
  s.submitted = false;
  EXPECT_EQ(DescribeShard(s, "/D"), "shard 1: 3/4 runs done, not submitted");
  s.done = 4;
  EXPECT_EQ(DescribeShard(s, "/D"), "shard 1: 4/4 runs done");
  s.exit_code = 0;
  EXPECT_EQ(DescribeShard(s, "/D"), "shard 1: 4/4 runs done, finished (exit 0)");
}

TEST(SlurmTest, RemoteProgressCountsOnlyTheRunsDoneSinceItsFirstLine) {
  RemoteProgress p(8);
  EXPECT_EQ(p.Line(2, 0, 0, 2), "2/8 runs done, 0 failed; tasks: 0 running, 2 pending; ETA ?");
  EXPECT_EQ(p.Line(2, 1, 2, 0), "2/8 runs done, 1 failed; tasks: 2 running, 0 pending; ETA ?");
  const std::string later = p.Line(4, 1, 2, 0);
  EXPECT_EQ(later.find("ETA ?"), std::string::npos) << later;
  EXPECT_NE(p.Line(8, 1, 0, 0).find("ETA 0s"), std::string::npos);
}

}  // namespace
}  // namespace bioforage::campaign
