// fastdds_peer: a second DDS vendor on bioforage's topics. Built from idl/bioforage.idl by
// fastddsgen (Fast DDS 2.9, Debian's libfastrtps-dev) at build time, it joins a run on loopback
// with the participant profile fastdds_loopback.xml and checks what it sees:
//
//   fastdds_peer --profile XML --domain D observe --robot N --robots R --arena-x X --arena-y Y
//     reads world state, Rw, target state and robot N's sensor frames (partition "robot<N>") until
//     it has --samples of each (and one Rw), checking every value; exit 0, or 1 naming what failed.
//   fastdds_peer --profile XML --domain D drive --robot N --robots R --wheel-base B --period DT
//     is robot N's agent: says hello, answers each of its frames with wheel speeds (spin left,
//     spin right, stand still) and checks from the world state that the world obeyed them.
//
// Before anything else it checks the profile: UDPv4 only, whitelisted to 127.0.0.1, every
// locator (discovery and user data) and the initial peer on 127.0.0.1, no multicast; and once
// discovery ran, that every UDP socket this process holds is bound to 127.0.0.1.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <cmath>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bioforagePubSubTypes.h"
#include "core/util/clock.h"
#include "process/flags.h"

namespace bioforage::interop {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msg = bioforage::msg;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;

constexpr double kPi = 3.14159265358979323846;

// Topic names exactly as transport/topics.h registers them on the Cyclone side.
constexpr char kSensorFrame[] = "bioforage_SensorFrame";
constexpr char kMotorCommand[] = "bioforage_MotorCommand";
constexpr char kTargetState[] = "bioforage_TargetState";
constexpr char kReward[] = "bioforage_Reward";
constexpr char kWorldState[] = "bioforage_WorldState";

struct Options {
  std::string profile;
  int domain = 0;
  int robot = 0;
  int robots = 1;
  int samples = 20;
  double timeout_s = 120;
  double arena_x = 0, arena_y = 0;    // observe: |x| <= arena_x, |y| <= arena_y
  double wheel_base = 0, period = 0;  // drive: the robot's wheel base (m), the tick (s)
  int phase_ticks = 60;               // drive: ticks per spin phase
};

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error(what);
}

std::string Describe(const LocatorList_t& list) {
  std::string out;
  for (const Locator_t& l : list) {
    out += (out.empty() ? "" : ", ") + IPLocator::toIPv4string(l) + ":" + std::to_string(l.port);
  }
  return out.empty() ? "none" : out;
}

void RequireLoopback(const LocatorList_t& list, const std::string& what, bool may_be_empty) {
  Require(may_be_empty || !list.empty(), what + " is empty");
  for (const Locator_t& l : list) {
    Require(l.kind == LOCATOR_KIND_UDPv4 && IPLocator::toIPv4string(l) == "127.0.0.1",
            what + " has " + IPLocator::toIPv4string(l) + ", not 127.0.0.1");
  }
}

// The participant's configuration, as loaded from the profile: loopback only, no multicast.
void CheckProfile(const fdds::DomainParticipantQos& qos) {
  const auto& wire = qos.wire_protocol();
  RequireLoopback(wire.builtin.metatrafficUnicastLocatorList, "metatraffic unicast locators",
                  false);
  RequireLoopback(wire.default_unicast_locator_list, "default unicast locators", false);
  RequireLoopback(wire.builtin.initialPeersList, "initial peers", false);
  Require(wire.builtin.metatrafficMulticastLocatorList.empty(), "metatraffic multicast is set");
  Require(wire.default_multicast_locator_list.empty(), "default multicast is set");
  Require(!qos.transport().use_builtin_transports, "the built-in transports are on");
  Require(qos.transport().user_transports.size() == 1, "not exactly one user transport");
  auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      qos.transport().user_transports.front());
  Require(udp != nullptr, "the user transport is not UDPv4");
  Require(udp->interfaceWhiteList == std::vector<std::string>{"127.0.0.1"},
          "the UDPv4 whitelist is not exactly 127.0.0.1");
  std::printf(
      "fastdds_peer: profile: metatraffic unicast %s, default unicast %s, initial peer %s, "
      "no multicast, UDPv4 on 127.0.0.1 only\n",
      Describe(wire.builtin.metatrafficUnicastLocatorList).c_str(),
      Describe(wire.default_unicast_locator_list).c_str(),
      Describe(wire.builtin.initialPeersList).c_str());
}

// Every UDP socket of this process (its fds matched with /proc/self/net/udp{,6}) is bound to
// 127.0.0.1: Fast DDS opened nothing on another interface, and nothing on multicast.
void CheckSockets() {
  std::set<std::string> inodes;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) {
      inodes.insert(target.substr(8, target.size() - 9));
    }
  }
  int count = 0;
  std::string ports;
  for (const char* table : {"/proc/self/net/udp", "/proc/self/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string slot, local, remote, state, queues, timer, retr, uid, timeout, inode;
      row >> slot >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
      if (inodes.count(inode) == 0) continue;
      ++count;
      const std::string addr = local.substr(0, local.find(':'));
      Require(addr == "0100007F",
              std::string("a UDP socket bound to ") + local + " in " + table + ", not 127.0.0.1");
      ports += " " + std::to_string(std::stoi(local.substr(local.find(':') + 1), nullptr, 16));
    }
  }
  Require(count > 0, "no UDP socket found for this process");
  std::printf("fastdds_peer: %d UDP sockets, all bound to 127.0.0.1 (ports%s)\n", count,
              ports.c_str());
}

// One participant with its entities; everything is deleted on the way out.
class Peer {
 public:
  Peer(const Options& opt) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    Require(factory->load_XML_profiles_file(opt.profile) == ReturnCode_t::RETCODE_OK,
            "cannot load the Fast DDS profile " + opt.profile);
    participant_ = factory->create_participant_with_profile(opt.domain, "bioforage_loopback");
    Require(participant_ != nullptr, "cannot create the participant");
    CheckProfile(participant_->get_qos());
  }
  ~Peer() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  // Registers the generated type under its scoped IDL name ("bioforage::msg::WorldState"), the
  // name Cyclone's idlc gives it too, and creates the topic.
  fdds::Topic* MakeTopic(const std::string& name, fdds::TopicDataType* type) {
    fdds::TypeSupport support(type);
    Require(support.register_type(participant_) == ReturnCode_t::RETCODE_OK,
            "cannot register " + support.get_type_name());
    fdds::Topic* t =
        participant_->create_topic(name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    Require(t != nullptr, "cannot create topic " + name);
    std::printf("fastdds_peer: topic %s, type %s\n", name.c_str(), support.get_type_name().c_str());
    return t;
  }

  // Reliable, transient-local readers and writers, as bioforage's own (transport/topics.h).
  fdds::DataReader* MakeReader(fdds::Topic* topic, const std::string& partition) {
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    if (!partition.empty()) sq.partition().push_back(partition.c_str());
    fdds::Subscriber* sub = participant_->create_subscriber(sq);
    Require(sub != nullptr, "cannot create a subscriber");
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    rq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 64;
    rq.data_sharing().off();
    fdds::DataReader* r = sub->create_datareader(topic, rq);
    Require(r != nullptr, "cannot create a reader on " + topic->get_name());
    return r;
  }

  fdds::DataWriter* MakeWriter(fdds::Topic* topic, const std::string& partition) {
    fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
    if (!partition.empty()) pq.partition().push_back(partition.c_str());
    fdds::Publisher* pub = participant_->create_publisher(pq);
    Require(pub != nullptr, "cannot create a publisher");
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 1;
    wq.data_sharing().off();
    fdds::DataWriter* w = pub->create_datawriter(topic, wq);
    Require(w != nullptr, "cannot create a writer on " + topic->get_name());
    return w;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
};

// Takes every valid sample waiting in `reader`, calling f(sample).
template <typename T, typename F>
void TakeAll(fdds::DataReader* reader, F&& f) {
  T sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) f(sample);
  }
}

bool Finite(double v) { return std::isfinite(v); }

// Counts a topic's samples and the first value that broke a rule.
struct Seen {
  int count = 0;
  long long last_tick = -2;
  std::string error;
  void Fail(const std::string& what) {
    if (error.empty()) error = what;
  }
};

int Observe(const Options& opt) {
  Peer peer(opt);
  auto* world = peer.MakeReader(peer.MakeTopic(kWorldState, new msg::WorldStatePubSubType()), "");
  auto* reward = peer.MakeReader(peer.MakeTopic(kReward, new msg::RewardPubSubType()), "");
  auto* target =
      peer.MakeReader(peer.MakeTopic(kTargetState, new msg::TargetStatePubSubType()), "");
  const std::string partition = "robot" + std::to_string(opt.robot);
  auto* frames =
      peer.MakeReader(peer.MakeTopic(kSensorFrame, new msg::SensorFramePubSubType()), partition);
  Seen ws, rw, ts, sf;
  const double start = NowSeconds();
  auto done = [&] {
    return ws.count >= opt.samples && ts.count >= opt.samples && sf.count >= opt.samples &&
           rw.count >= 1;
  };
  bool sockets_checked = false;
  while (!done() && NowSeconds() - start < opt.timeout_s) {
    world->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 50000000));
    TakeAll<msg::WorldState>(world, [&](const msg::WorldState& s) {
      if (s.tick() <= ws.last_tick) ws.Fail("world state ticks not increasing");
      ws.last_tick = s.tick();
      if (static_cast<int>(s.robots().size()) != opt.robots) ws.Fail("world state robot count");
      for (const msg::RobotState& r : s.robots()) {
        const msg::Pose2D& p = r.pose();
        if (!Finite(p.x()) || !Finite(p.y()) || std::abs(p.x()) > opt.arena_x ||
            std::abs(p.y()) > opt.arena_y) {
          ws.Fail("robot " + std::to_string(r.robot_id()) + " outside the arena at tick " +
                  std::to_string(s.tick()));
        }
      }
      ++ws.count;
    });
    TakeAll<msg::Reward>(reward, [&](const msg::Reward& r) {
      if (r.cycle() < 1 || r.cycle() <= rw.last_tick) rw.Fail("Rw cycles not 1, 2, ...");
      if (!(r.rw_time() > 0) || !(r.sim_time() > 0)) rw.Fail("Rw times not positive");
      rw.last_tick = r.cycle();
      ++rw.count;
    });
    TakeAll<msg::TargetState>(target, [&](const msg::TargetState& t) {
      if (t.tick() < -1 || t.tick() < ts.last_tick) ts.Fail("target state ticks going back");
      if (t.tick() >= 0 && t.tick() > ts.last_tick) ++ts.count;
      ts.last_tick = t.tick();
    });
    TakeAll<msg::SensorFrame>(frames, [&](const msg::SensorFrame& f) {
      if (f.robot_id() != opt.robot) sf.Fail("a frame of robot " + std::to_string(f.robot_id()));
      // The run's last frame (finished) repeats the last tick.
      if (f.tick() < sf.last_tick || (f.tick() == sf.last_tick && !f.finished())) {
        sf.Fail("frame ticks not increasing");
      }
      if (f.width() == 0 || f.image().size() != 3u * f.width() * f.height()) {
        sf.Fail("image of " + std::to_string(f.image().size()) + " bytes for " +
                std::to_string(f.width()) + " x " + std::to_string(f.height()));
      }
      for (float d : f.range_m()) {
        if (!std::isfinite(d) || d < 0) sf.Fail("a range not >= 0");
      }
      if (sf.count == 0) {
        std::printf("fastdds_peer: first frame of robot %d: tick %lld, image %u x %u (%zu bytes)\n",
                    f.robot_id(), static_cast<long long>(f.tick()), f.width(), f.height(),
                    f.image().size());
      }
      sf.last_tick = f.tick();
      ++sf.count;
    });
    if (!sockets_checked && ws.count > 0) {
      CheckSockets();  // discovery is done: every socket Fast DDS opens is open
      sockets_checked = true;
    }
  }
  std::printf(
      "fastdds_peer: world state %d (last tick %lld), target state %d, Rw %d, robot %d's "
      "frames %d (last tick %lld)\n",
      ws.count, ws.last_tick, ts.count, rw.count, opt.robot, sf.count, sf.last_tick);
  std::string errors;
  for (const auto& [name, seen] : std::map<std::string, const Seen*>{
           {"world state", &ws}, {"Rw", &rw}, {"target state", &ts}, {"frames", &sf}}) {
    if (!seen->error.empty()) errors += " " + name + ": " + seen->error + ";";
  }
  if (!done()) errors += " timed out before every topic had its samples;";
  if (!errors.empty()) {
    std::fprintf(stderr, "fastdds_peer: FAILED:%s\n", errors.c_str());
    return kExitFailure;
  }
  std::printf("fastdds_peer: observe OK\n");
  return kExitOk;
}

double Wrap(double a) { return std::remainder(a, 2 * kPi); }

// The wheel speeds robot N is told for the k-th tick since the first frame answered.
std::pair<double, double> DriveCommand(int k, int phase) {
  constexpr double kSpin = 0.1;               // m/s per wheel: (0.1 + 0.1) / wheel base rad/s
  if (k < phase) return {-kSpin, kSpin};      // spin counter-clockwise
  if (k < 2 * phase) return {kSpin, -kSpin};  // spin clockwise
  return {0.0, 0.0};                          // stand still
}

int Drive(const Options& opt) {
  Peer peer(opt);
  // Commands travel in the robot's partition, as the frames do (transport/topics.h).
  auto* commands = peer.MakeWriter(peer.MakeTopic(kMotorCommand, new msg::MotorCommandPubSubType()),
                                   "robot" + std::to_string(opt.robot));
  auto* frames = peer.MakeReader(peer.MakeTopic(kSensorFrame, new msg::SensorFramePubSubType()),
                                 "robot" + std::to_string(opt.robot));
  auto* world = peer.MakeReader(peer.MakeTopic(kWorldState, new msg::WorldStatePubSubType()), "");
  const double start = NowSeconds();
  auto timed_out = [&] { return NowSeconds() - start > opt.timeout_s; };
  // The world's command reader must be matched before the hello, or the hello may be lost.
  fdds::PublicationMatchedStatus matched;
  while (commands->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
         matched.current_count == 0) {
    Require(!timed_out(), "no reader of " + std::string(kMotorCommand) + " matched");
    frames->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20000000));
  }
  msg::MotorCommand c;
  c.robot_id(opt.robot);
  c.tick(-1);  // hello
  Require(commands->write(&c), "cannot write the hello");
  std::printf("fastdds_peer: the world's command reader matched; hello sent for robot %d\n",
              opt.robot);
  CheckSockets();

  const int total = 2 * opt.phase_ticks + 20;
  long long first = -1, answered = -1;
  std::map<long long, std::pair<double, double>> sent;  // tick -> (left, right)
  std::map<long long, msg::RobotState> states;          // tick -> robot N's state
  while (states.empty() || states.rbegin()->first < first + total + 1 || first < 0) {
    Require(!timed_out(), "timed out driving robot " + std::to_string(opt.robot));
    frames->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20000000));
    TakeAll<msg::SensorFrame>(frames, [&](const msg::SensorFrame& f) {
      if (f.robot_id() != opt.robot || f.tick() <= answered || f.finished()) return;
      if (first < 0) first = f.tick();
      const int k = static_cast<int>(f.tick() - first);
      if (k >= total) return;  // done: no more answers
      const auto [left, right] = DriveCommand(k, opt.phase_ticks);
      c.tick(f.tick());
      c.left_mps(left);
      c.right_mps(right);
      Require(commands->write(&c), "cannot write a command");
      sent[f.tick()] = {left, right};
      answered = f.tick();
    });
    TakeAll<msg::WorldState>(world, [&](const msg::WorldState& s) {
      for (const msg::RobotState& r : s.robots()) {
        if (r.robot_id() == opt.robot) states[s.tick()] = r;
      }
    });
  }
  // Compare each phase's rotation (and the last phase's stillness) with the commands.
  double turned[3] = {0, 0, 0}, expected[3] = {0, 0, 0}, moved[3] = {0, 0, 0};
  bool alive = true;
  for (auto it = states.lower_bound(first); std::next(it) != states.end(); ++it) {
    const auto next = std::next(it);
    if (next->first > first + total) break;
    alive = alive && next->second.alive();
    const int phase = std::min(2, static_cast<int>((it->first - first) / opt.phase_ticks));
    double want = 0;
    for (long long t = it->first; t < next->first; ++t) {
      const auto cmd = sent.count(t) ? sent[t] : std::pair<double, double>{0, 0};
      want += (cmd.second - cmd.first) / opt.wheel_base * opt.period;
    }
    const msg::Pose2D& a = it->second.pose();
    const msg::Pose2D& b = next->second.pose();
    turned[phase] += Wrap(b.theta() - a.theta());
    expected[phase] += want;
    moved[phase] += std::hypot(b.x() - a.x(), b.y() - a.y());
  }
  std::printf(
      "fastdds_peer: robot %d from tick %lld: turned %.3f rad (commanded %.3f), %.3f "
      "(commanded %.3f), then %.4f (commanded 0) and moved %.4f m while told to stand "
      "still; %zu commands sent\n",
      opt.robot, first, turned[0], expected[0], turned[1], expected[1], turned[2], moved[2],
      sent.size());
  std::string errors;
  for (int p = 0; p < 2; ++p) {
    if (std::abs(expected[p]) < 1.0 ||
        std::abs(turned[p] - expected[p]) > 0.1 * std::abs(expected[p])) {
      errors += " phase " + std::to_string(p) + " turned " + std::to_string(turned[p]) +
                " rad, commanded " + std::to_string(expected[p]) + ";";
    }
  }
  if (std::abs(turned[2]) > 0.02 || moved[2] > 0.005) errors += " robot moved when told to stop;";
  if (!alive) errors += " the world reports the robot not alive;";
  if (!errors.empty()) {
    std::fprintf(stderr, "fastdds_peer: FAILED:%s\n", errors.c_str());
    return kExitFailure;
  }
  std::printf("fastdds_peer: drive OK\n");
  return kExitOk;
}

int Main(int argc, char** argv) {
  flags::App app("fastdds_peer: a Fast DDS participant on bioforage's topics (the interop test)",
                 "fastdds_peer");
  CommonFlags common;
  AddCommonFlags(app, "fastdds_peer", &common);
  Options opt;
  app.add_option("--profile", opt.profile, "Fast DDS XML profile (fastdds_loopback.xml)")
      ->required()
      ->check(flags::ExistingFile);
  AddDomainFlag(app, &opt.domain);
  app.add_option("--robot", opt.robot, "The robot whose frames to read (and, drive: to drive)")
      ->capture_default_str();
  app.add_option("--robots", opt.robots, "Robots in the run")->capture_default_str();
  app.add_option("--timeout", opt.timeout_s, "Give up after this long, s")->capture_default_str();
  app.require_subcommand(1);
  flags::App* observe = app.add_subcommand("observe", "Read a run's topics and check the values");
  observe->add_option("--samples", opt.samples, "Samples of each topic to check")
      ->capture_default_str();
  observe->add_option("--arena-x", opt.arena_x, "Half the arena's width (x), m")->required();
  observe->add_option("--arena-y", opt.arena_y, "Half the arena's height (y), m")->required();
  flags::App* drive = app.add_subcommand("drive", "Be robot N's agent and check it is obeyed");
  drive->add_option("--wheel-base", opt.wheel_base, "The robot's wheel base, m")->required();
  drive->add_option("--period", opt.period, "The control period (one tick), s")->required();
  drive->add_option("--phase-ticks", opt.phase_ticks, "Ticks per spin phase")
      ->capture_default_str();
  return RunApp(app, common, argc, argv,
                [&] { return observe->parsed() ? Observe(opt) : Drive(opt); });
}

}  // namespace
}  // namespace bioforage::interop

int main(int argc, char** argv) { return bioforage::interop::Main(argc, argv); }
