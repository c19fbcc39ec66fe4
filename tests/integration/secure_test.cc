// DDS Security (bioforage certs, --secure DIR) against real runs: a secure run completes with the
// events of a plain one; a participant without credentials discovers none of the run's topics
// and moves no robot; agent 1's credentials can neither read robot 2's frames nor move robot 2;
// the observer's read the world's state and no robot's frames or agent's telemetry, and write
// nothing;
// credentials signed by another CA are refused at start with exit 2. Every process is a Child,
// every wait has a deadline.
#include <bioforage.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/exit_codes.h"
#include "core/util/clock.h"
#include "process/child.h"
#include "tests/util/test_util.h"
#include "transport/dds.h"
#include "transport/security.h"
#include "transport/topics.h"

namespace bioforage {
namespace {

// The helpers of tests/util/test_util.h are called by their full names here.
using std::chrono::milliseconds;
using std::chrono::seconds;

// `bioforage certs DIR --robots N`; asserts it succeeded.
void MakeCerts(const testing::ScratchDir& scratch, const std::string& dir, int robots) {
  const std::string log = scratch.path() + "/certs.log";
  ASSERT_EQ(testing::RunCommand(testing::BinDir() + "/bioforage certs " + dir + " --robots " +
                                    std::to_string(robots),
                                log, 60),
            0)
      << testing::ReadFile(log);
}

std::string RunLine(const std::string& args, int domain) {
  return testing::BinDir() + "/bioforage run " + args + " --domain " + std::to_string(domain) +
         " --quiet --no-pictures";
}

TEST(IntegrationSecureTest, ASecureRunCompletesWithThePlainRunsEvents) {
  testing::ScratchDir dir("secure");
  const std::string creds = dir.path() + "/creds";
  MakeCerts(dir, creds, 2);
  for (const char* f : {"ca.pem", "governance.p7s", "world.pem", "agent-1.permissions.p7s"}) {
    EXPECT_TRUE(std::filesystem::exists(creds + "/" + f)) << f;
  }
  const std::string args = "--robots 2 --cycles 2 --seed 3";
  const std::string log = dir.path() + "/secure.log";
  ASSERT_EQ(
      testing::RunCommand(RunLine(args + " --secure " + creds + " --out " + dir.path() + "/secure",
                                  testing::UniqueDomain()),
                          log, 200),
      0)
      << testing::ReadFile(log) << testing::ReadFile(dir.path() + "/secure/logs/world.log");
  EXPECT_EQ(testing::ReadJson(dir.path() + "/secure/summary.json")["cycles_completed"], 2);
  ASSERT_EQ(testing::RunCommand(
                RunLine(args + " --out " + dir.path() + "/plain", testing::UniqueDomain()),
                dir.path() + "/plain.log", 200),
            0);
  EXPECT_EQ(testing::ReadFile(dir.path() + "/secure/events.csv"),
            testing::ReadFile(dir.path() + "/plain/events.csv"));
}

// The topics of the run's endpoints a participant discovers within `wait_s`, its own excepted.
std::set<std::string> DiscoveredTopics(const dds::Participant& p, double wait_s) {
  dds::Entity pubs(dds::Check(
      dds_create_reader(p.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr), "pubs"));
  dds::Entity subs(dds::Check(
      dds_create_reader(p.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr), "subs"));
  dds_guid_t own;
  dds::Check(dds_get_guid(p.handle(), &own), "own GUID");
  std::set<std::string> topics;
  const double start = NowSeconds();
  while (NowSeconds() - start < wait_s) {
    for (dds_entity_t reader : {pubs.handle(), subs.handle()}) {
      void* samples[16] = {nullptr};
      dds_sample_info_t infos[16];
      const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
      for (int i = 0; i < n; ++i) {
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        if (infos[i].valid_data && !std::equal(own.v, own.v + 16, e->participant_key.v)) {
          topics.insert(e->topic_name);
        }
      }
      if (n > 0) dds_return_loan(reader, samples, n);
    }
    dds_sleepfor(DDS_MSECS(50));
  }
  return topics;
}

// Writes `sample` in robot `partition`'s partition until the world log has `line` (true) or
// `tries` seconds passed (false).
bool WriteUntilLogged(const dds::Participant& p, int partition, bioforage_msg_MotorCommand sample,
                      const std::string& world_log, const std::string& line, int tries,
                      Child* run) {
  topics::Topic<topics::MotorCommandTopic> topic(p);
  topics::Writer<topics::MotorCommandTopic> w(p, topic, partition);
  for (int attempt = 0; attempt < tries; ++attempt) {
    w.Write(sample);
    if (testing::WaitForText(world_log, line, 1.0, run)) return true;
  }
  return false;
}

TEST(IntegrationSecureTest, StrangersAndOtherAgentsCanNeitherReadNorMoveARobot) {
  testing::ScratchDir dir("secure-intruder");
  const std::string creds = dir.path() + "/creds";
  MakeCerts(dir, creds, 3);
  const int domain = testing::UniqueDomain();
  const std::string out = dir.path() + "/out";
  // Paced to the wall clock, so it is still going when the intruders are done (its max
  // simulated time only a cap); then stopped with SIGINT.
  Child run =
      testing::Start({testing::BinDir() + "/bioforage", "run", "--robots", "3", "--cycles", "50",
                      "--seed", "2", "--realtime", "--max-sim-time", "300", "--secure", creds,
                      "--domain", std::to_string(domain), "--quiet", "--no-pictures", "--out", out},
                     dir.path() + "/run.log");
  const std::string world_log = out + "/logs/world.log";
  ASSERT_TRUE(testing::WaitForText(world_log, "starting with 3 of 3 agents", 90, &run))
      << testing::ReadFile(world_log) << testing::ReadFile(dir.path() + "/run.log");

  bioforage_msg_MotorCommand rogue{};
  rogue.robot_id = 1;
  rogue.tick = 1000000;  // a plain run logs "dropped a command from robot 1 for tick 1000000"
  {
    // No credentials: it sees none of the run's topics, and the world never gets its commands.
    dds::Participant stranger(domain);
    EXPECT_EQ(DiscoveredTopics(stranger, 3.0), std::set<std::string>{});
    EXPECT_FALSE(WriteUntilLogged(stranger, 1, rogue, world_log, "for tick 1000000", 3, &run));
  }
  {
    // Agent 1's credentials: robot 1's frames arrive, robot 2's partition is refused.
    dds::Participant impostor(domain, dds::OnNetwork({}, {creds, dds::AgentIdentity(1)}));
    topics::Topic<topics::SensorFrameTopic> frames(impostor);
    topics::Topic<topics::MotorCommandTopic> commands(impostor);
    EXPECT_THROW(topics::Reader<topics::SensorFrameTopic>(impostor, frames, 2), dds::DdsError);
    EXPECT_THROW(topics::Writer<topics::MotorCommandTopic>(impostor, commands, 2), dds::DdsError);
    topics::Reader<topics::SensorFrameTopic> own(impostor, frames, 1);
    bool got_frame = false;
    const double start = NowSeconds();
    while (!got_frame && NowSeconds() - start < 20) {
      own.Wait(milliseconds(200));
      own.TakeAll([&](const bioforage_msg_SensorFrame* f, const dds::SampleInfo&) {
        if (f != nullptr && f->robot_id == 1) got_frame = true;
      });
    }
    EXPECT_TRUE(got_frame) << "agent 1's credentials read no frame of robot 1";
    // A command for robot 2 in its own partition: the world drops it and says so.
    rogue.robot_id = 2;
    rogue.tick = 1;
    EXPECT_TRUE(WriteUntilLogged(impostor, 1, rogue, world_log,
                                 "dropped a command from robot 2 for tick 1 at tick", 20, &run))
        << testing::ReadFile(world_log);
  }
  {
    // The observer's credentials: the world's state arrives; no robot's frames, no agent's
    // telemetry, and it may write nothing.
    dds::Participant observer(domain, dds::OnNetwork({}, {creds, "observer"}));
    // Refused at the topic (no rule names it) or at the reader or writer.
    auto refused = [&](auto make) {
      try {
        make();
      } catch (const dds::DdsError&) {
        return true;
      }
      return false;
    };
    using topics::AgentTelemetryTopic, topics::MotorCommandTopic, topics::SensorFrameTopic;
    for (int r : {0, 1, 2}) {
      EXPECT_TRUE(refused([&] {
        topics::Topic<SensorFrameTopic> t(observer);
        topics::Reader<SensorFrameTopic> x(observer, t, r);
      })) << "robot "
          << r << "'s frames";
      EXPECT_TRUE(refused([&] {
        topics::Topic<MotorCommandTopic> t(observer);
        topics::Writer<MotorCommandTopic> x(observer, t, r);
      })) << "robot "
          << r << "'s commands";
    }
    EXPECT_TRUE(refused([&] {
      topics::Topic<AgentTelemetryTopic> t(observer);
      topics::Reader<AgentTelemetryTopic> x(observer, t);
    }));
    topics::Topic<topics::WorldStateTopic> states(observer);
    EXPECT_TRUE(refused([&] { topics::Writer<topics::WorldStateTopic> x(observer, states); }));
    topics::Reader<topics::WorldStateTopic> world(observer, states);
    // The first state it reads, then one 40 ticks (2 s of the paced run) later: the world has
    // had those ticks to take the impostor's leaving for agent 2's (checked below).
    int64_t first_tick = -1;
    int64_t last_tick = -1;
    const double start = NowSeconds();
    while ((first_tick < 0 || last_tick < first_tick + 40) && NowSeconds() - start < 20) {
      world.Wait(milliseconds(200));
      world.TakeAll([&](const bioforage_msg_WorldState* s, const dds::SampleInfo&) {
        if (s == nullptr) return;
        if (first_tick < 0) first_tick = s->tick;
        last_tick = s->tick;
      });
    }
    EXPECT_GE(first_tick, 0) << "the observer's credentials read no world state";
    EXPECT_GE(last_tick, first_tick + 40) << "the world did not go on while the observer read";
  }
  // The run went on through the intruders; what the world logged until now is theirs (once
  // stopped, every agent leaves).
  ASSERT_TRUE(run.Running()) << testing::ReadFile(world_log)
                             << testing::ReadFile(dir.path() + "/run.log");
  const std::string log = testing::ReadFile(world_log);
  EXPECT_NE(log.find("written in another robot's partition (robot1)"), std::string::npos) << log;
  EXPECT_EQ(log.find("for tick 1000000"), std::string::npos) << log;
  EXPECT_EQ(log.find("agent 2 is gone"), std::string::npos) << log;  // the impostor's leaving
  kill(run.pid(), SIGINT);
  ASSERT_TRUE(run.Wait(seconds(60))) << testing::ReadFile(world_log);
  EXPECT_EQ(run.exit_code(), kExitSigint) << testing::ReadFile(dir.path() + "/run.log");
}

TEST(IntegrationSecureTest, PermissionsSignedByAnotherCaAreRefusedAtStart) {
  testing::ScratchDir dir("secure-ca");
  const std::string creds = dir.path() + "/creds";
  const std::string other = dir.path() + "/other";
  MakeCerts(dir, creds, 1);
  MakeCerts(dir, other, 1);
  std::filesystem::copy_file(other + "/world.permissions.p7s", creds + "/world.permissions.p7s",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string expected =
      creds + "/world.permissions.p7s: not signed by the permissions CA " + creds + "/ca.pem";
  const std::string log = dir.path() + "/run.log";
  EXPECT_EQ(testing::RunCommand(
                RunLine("--robots 1 --cycles 1 --secure " + creds + " --out " + dir.path() + "/out",
                        testing::UniqueDomain()),
                log, 60),
            kExitBadInput);
  EXPECT_NE(testing::ReadFile(log).find(expected), std::string::npos) << testing::ReadFile(log);
  // The world alone says the same.
  const std::string world_log = dir.path() + "/world.log";
  EXPECT_EQ(testing::RunCommand(testing::BinDir() + "/world --domain " +
                                    std::to_string(testing::UniqueDomain()) + " --secure " + creds,
                                world_log, 60),
            kExitBadInput);
  EXPECT_NE(testing::ReadFile(world_log).find(expected), std::string::npos)
      << testing::ReadFile(world_log);
}

}  // namespace
}  // namespace bioforage
