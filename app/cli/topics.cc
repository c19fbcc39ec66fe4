// bioforage topics: the topics of the runs on a domain, with their types, writers and readers
// (Cyclone's built-in DCPSPublication / DCPSSubscription topics), optionally their rates.
// bioforage echo TOPIC: each sample of a topic as one line of text, live, like `ros2 topic echo`.
//
// Both only read: they create readers (never a writer), so the world never counts them as an
// agent and lockstep goes on as without them. The topic-specific parts (names for people, DDS
// names, types, QoS, who writes and reads, how each sample is printed) are the one table
// Topics() below; docs/outputs.md's topic table is TopicTableMarkdown() of it (a unit test
// compares them).
#include "transport/topics.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "app/cli/commands.h"
#include "core/colours.h"
#include "core/util/clock.h"
#include "process/flags.h"
#include "process/network_flags.h"
#include "process/security_flags.h"
#include "process/signals.h"
#include "transport/dds.h"
#include "transport/discovery.h"

namespace bioforage::cli {
namespace {

std::string Format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

std::string ColourText(int colour) {
  if (colour == 0) return "-";
  if (colour < 1 || colour > kNumColours) return std::to_string(colour);
  return std::string(1, Letter(colour));
}

template <typename Seq, typename F>
std::string List(const Seq& seq, F&& item) {
  std::string out = "[";
  for (uint32_t i = 0; i < seq._length; ++i) out += (i ? "," : "") + item(seq._buffer[i]);
  return out + "]";
}

const char* Bool(bool b) { return b ? "true" : "false"; }

// --- One line per sample; "" when the sample is not for the robot asked (-1: every robot). ----

std::string WorldStateLine(const bioforage_msg_WorldState& s, int robot) {
  std::string out = Format("tick=%lld sim_time=%.2f active_target=%d robots=[",
                           static_cast<long long>(s.tick), s.sim_time, s.active_target);
  bool first = true;
  for (uint32_t i = 0; i < s.robots._length; ++i) {
    const bioforage_msg_RobotState& r = s.robots._buffer[i];
    if (robot >= 0 && r.robot_id != robot) continue;
    out += Format("%s{id=%d x=%.3f y=%.3f theta=%.3f travelled_m=%.2f alive=%s}", first ? "" : " ",
                  r.robot_id, r.pose.x, r.pose.y, r.pose.theta, r.travelled_m, Bool(r.alive));
    first = false;
  }
  return out + "] on_target=" + List(s.on_target, [](int32_t v) { return std::to_string(v); });
}

// "64x32 rgb8 6144 B colours={B:120 Y:12}": the pixels of each target colour, as rendered.
std::string ImageSummary(const bioforage_msg_SensorFrame& f) {
  const size_t bytes = f.image._length;
  std::string out = Format("%ux%u rgb8 %zu B", f.width, f.height, bytes);
  if (bytes != static_cast<size_t>(f.width) * f.height * 3) return out + " (NOT width*height*3)";
  std::string seen;
  for (int c = 1; c <= kNumColours; ++c) {
    const auto& rgb = Info(c).rgb;
    size_t n = 0;
    for (size_t p = 0; p + 2 < bytes; p += 3) {
      const uint8_t* px = f.image._buffer + p;
      n += px[0] == rgb[0] && px[1] == rgb[1] && px[2] == rgb[2];
    }
    if (n > 0) seen += Format("%s%c:%zu", seen.empty() ? "" : " ", Letter(c), n);
  }
  return out + " colours={" + seen + "}";
}

std::string SensorFrameLine(const bioforage_msg_SensorFrame& f, int robot) {
  if (robot >= 0 && f.robot_id != robot) return "";
  return Format("robot=%d tick=%lld sim_time=%.2f cycle=%d finished=%s image=", f.robot_id,
                static_cast<long long>(f.tick), f.sim_time, f.cycle, Bool(f.finished)) +
         ImageSummary(f) +
         Format(" range_m=[%.3f,%.3f,%.3f] contact=[%d,%d,%d] ground_colour=%s", f.range_m[0],
                f.range_m[1], f.range_m[2], f.contact[0], f.contact[1], f.contact[2],
                ColourText(f.ground_colour).c_str());
}

std::string MotorCommandLine(const bioforage_msg_MotorCommand& c, int robot) {
  if (robot >= 0 && c.robot_id != robot) return "";
  return Format("robot=%d tick=%lld%s left_mps=%.3f right_mps=%.3f", c.robot_id,
                static_cast<long long>(c.tick), c.tick < 0 ? " (hello)" : "", c.left_mps,
                c.right_mps);
}

std::string TargetStateLine(const bioforage_msg_TargetState& t, int) {
  return Format("tick=%lld cycle=%d active_target=%d active_colour=%s sequence_pos=%d finished=%s",
                static_cast<long long>(t.tick), t.cycle, t.active_target,
                ColourText(t.active_colour).c_str(), t.sequence_pos, Bool(t.finished));
}

std::string RewardLine(const bioforage_msg_Reward& r, int) {
  return Format("cycle=%d tick=%lld sim_time=%.2f rw_time=%.2f", r.cycle,
                static_cast<long long>(r.tick), r.sim_time, r.rw_time);
}

std::string TargetContactLine(const bioforage_msg_TargetContact& c, int robot) {
  if (robot >= 0 && c.robot_id != robot) return "";
  return Format("tick=%lld robot=%d target=%d colour=%s cycle=%d", static_cast<long long>(c.tick),
                c.robot_id, c.target, ColourText(c.colour).c_str(), c.cycle);
}

std::string TelemetryLine(const bioforage_msg_AgentTelemetry& t, int robot) {
  if (robot >= 0 && t.robot_id != robot) return "";
  return Format("robot=%d cycle=%d tick=%lld ", t.robot_id, t.cycle,
                static_cast<long long>(t.tick)) +
         "colours=" + List(t.colours, ColourText) +
         " thresholds=" + List(t.thresholds, [](float v) { return Format("%.2f", v); }) +
         " spikes=" + List(t.spikes, [](uint32_t v) { return std::to_string(v); }) +
         " retrieved=" + List(t.retrieved, ColourText);
}

// --- The table -------------------------------------------------------------------------------

// One reader of one topic, whatever its type.
class EchoReader {
 public:
  virtual ~EchoReader() = default;
  // Takes what arrived: f(line, source timestamp) per valid sample for the robot asked.
  virtual void Take(const std::function<void(const std::string&, int64_t)>& f) = 0;
};

// A reader of the topic of traits Tr (transport/topics.h) with Tr's QoS, except the partition:
// robot N's, or every robot's ("robot*") for robot -1 where Tr has one partition per robot.
template <typename Tr>
class TypedEchoReader : public EchoReader {
 public:
  using Sample = typename Tr::Sample;
  using LineFn = std::string (*)(const Sample&, int);
  TypedEchoReader(const dds::Participant& p, dds::WaitSet& waitset, LineFn line, int robot)
      : topic_(p), reader_(p, topic_, ReaderQos(robot)), line_(line), robot_(robot) {
    waitset.Attach(reader_);
  }
  void Take(const std::function<void(const std::string&, int64_t)>& f) override {
    reader_.TakeAll([&](const Sample* s, const dds::SampleInfo& info) {
      if (s == nullptr) return;
      const std::string text = line_(*s, robot_);
      if (!text.empty()) f(text, info.source_timestamp_ns);
    });
  }

 private:
  static dds::QosSpec ReaderQos(int robot) {
    dds::QosSpec q = Tr::Qos(robot < 0 ? 0 : robot);
    if (robot < 0 && !q.partition.empty()) q.partition = "robot*";
    return q;
  }
  topics::Topic<Tr> topic_;
  dds::Reader<Sample> reader_;
  LineFn line_;
  int robot_;
};

struct TopicEntry {
  std::string name;      // for people: world-state
  std::string dds_name;  // bioforage_WorldState
  const dds_topic_descriptor_t* desc;
  dds::QosSpec qos;  // as the writers and their readers use it (sensor frames: robot 0's)
  std::string key, partition, writers, readers, rate;
  // A reader of this topic: for robot N (its partition, its samples) or every robot (-1).
  std::function<std::unique_ptr<EchoReader>(const dds::Participant&, dds::WaitSet&, int)> subscribe;
};

template <typename Tr>
TopicEntry Entry(std::string name, std::string key, std::string partition, std::string writers,
                 std::string readers, std::string rate, typename TypedEchoReader<Tr>::LineFn line) {
  return TopicEntry{
      std::move(name),
      Tr::kName,
      Tr::Descriptor(),
      Tr::Qos(0),
      std::move(key),
      std::move(partition),
      std::move(writers),
      std::move(readers),
      std::move(rate),
      [line](const dds::Participant& p, dds::WaitSet& ws, int robot) {
        return std::unique_ptr<EchoReader>(new TypedEchoReader<Tr>(p, ws, line, robot));
      }};
}

const std::vector<TopicEntry>& Topics() {
  using namespace topics;  // NOLINT: the topic traits of transport/topics.h
  static const std::vector<TopicEntry> table = {
      Entry<WorldStateTopic>("world-state", "-", "default", "world",
                             "supervisor, `bioforage run` (--view, --snapshot-every)", "1 per tick",
                             WorldStateLine),
      Entry<SensorFrameTopic>("sensor-frame", "robot_id", "`robot<N>`",
                              "world (one writer per robot)", "agent N", "1 per robot per tick",
                              SensorFrameLine),
      Entry<MotorCommandTopic>("motor-command", "robot_id", "`robot<N>`", "agent N", "world",
                               "1 per robot per tick, and a hello (tick -1)", MotorCommandLine),
      Entry<TargetStateTopic>("target-state", "-", "default", "supervisor",
                              "world, `bioforage run`", "1 per tick, and one at start (tick -1)",
                              TargetStateLine),
      Entry<RewardTopic>("reward", "-", "default", "supervisor", "agents, `bioforage run`",
                         "1 per Rw", RewardLine),
      Entry<TargetContactTopic>("target-contact", "-", "default", "world", "`bioforage run`",
                                "1 per tick per robot on the active target", TargetContactLine),
      Entry<AgentTelemetryTopic>("agent-telemetry", "robot_id", "default", "agent N", "supervisor",
                                 "1 per agent per Rw", TelemetryLine),
  };
  return table;
}

const TopicEntry* FindTopic(const std::string& name) {
  for (const TopicEntry& e : Topics()) {
    if (e.name == name || e.dds_name == name) return &e;
  }
  return nullptr;
}

std::string QosText(const dds::QosSpec& q) {
  std::string out = q.reliable ? "reliable" : "best-effort";
  out += q.transient_local ? ", transient-local" : ", volatile";
  out += q.depth > 0 ? ", keep-last " + std::to_string(q.depth) : ", keep-all";
  if (q.liveliness_lease_s > 0) out += Format(", liveliness %.1f s", q.liveliness_lease_s);
  return out;
}

// --- bioforage topics: discovery through the built-in topics ---------------------------------

struct Endpoints {
  std::string type;
  std::set<std::string> writers, readers;  // endpoint GUIDs
  std::set<std::string> partitions;
};

void NoteEndpoint(std::map<std::string, Endpoints>* topics, const dds::DiscoveredEndpoint& e) {
  Endpoints& t = (*topics)[e.topic];
  t.type = e.type;
  std::set<std::string>& set = e.writer ? t.writers : t.readers;
  if (!e.alive) {
    set.erase(e.guid);
    return;
  }
  set.insert(e.guid);
  t.partitions.insert(e.partitions.begin(), e.partitions.end());
}

// Samples per second and latency (source timestamp to receipt, same host) of the samples written
// since `since`: the history a transient-local writer hands a late joiner is not counted.
struct Rate {
  int64_t since = dds::NowNs();
  long long samples = 0;
  double latency_sum = 0, latency_max = 0;
  std::string Text(double seconds) const {
    if (samples == 0) return "0/s";
    return Format("%.1f/s, latency %.2f ms (max %.2f)", samples / seconds,
                  latency_sum / samples * 1e3, latency_max * 1e3);
  }
  void Add(int64_t source) {
    if (source < since) return;
    const double latency_s = static_cast<double>(dds::NowNs() - source) * 1e-9;
    ++samples;
    latency_sum += latency_s;
    latency_max = std::max(latency_max, latency_s);
  }
};

// The participant options of a tool that joins as an observer (identity "observer" by default).
dds::ParticipantOptions ObserverOptions(const NetworkFlags& net, const SecureFlags& secure) {
  return dds::OnNetwork(net.resolved, {secure.dir, secure.IdentityOr("observer")});
}

int ListTopics(int domain, double wait_s, bool rates, const NetworkFlags& net,
               const SecureFlags& secure) {
  dds::Participant participant(domain, ObserverOptions(net, secure));
  dds::Discovery discovery(participant);  // this participant's own endpoints left out
  dds::WaitSet waitset(participant);
  std::vector<std::unique_ptr<EchoReader>> readers;
  std::vector<Rate> rate(Topics().size());
  if (rates) {
    for (const TopicEntry& e : Topics()) readers.push_back(e.subscribe(participant, waitset, -1));
  }
  std::map<std::string, Endpoints> topics;
  std::set<std::string> participants;
  const double start = NowSeconds();
  while (NowSeconds() - start < wait_s && !StopRequested()) {
    waitset.Wait(std::chrono::milliseconds(50));
    for (size_t i = 0; i < readers.size(); ++i) {
      readers[i]->Take([&](const std::string&, int64_t source) { rate[i].Add(source); });
    }
  }
  for (const dds::DiscoveredEndpoint& e : discovery.TakeEndpoints()) NoteEndpoint(&topics, e);
  for (const dds::DiscoveredParticipant& p : discovery.TakeParticipants()) {
    if (p.alive) participants.insert(p.guid);
  }
  std::printf("domain %d: %zu participants besides this one, %zu topics\n", domain,
              participants.size(), topics.size());
  std::printf("%-25s %-16s %-30s %7s %7s  %-20s %s\n", "TOPIC", "NAME", "TYPE", "WRITERS",
              "READERS", "PARTITIONS", rates ? "RATE" : "");
  const double elapsed = NowSeconds() - start;
  for (const auto& [name, t] : topics) {
    const TopicEntry* e = FindTopic(name);
    std::string partitions;
    for (const std::string& s : t.partitions) partitions += (partitions.empty() ? "" : ",") + s;
    const std::string rate_text =
        rates && e != nullptr ? rate[e - Topics().data()].Text(elapsed) : "";
    std::printf("%-25s %-16s %-30s %7zu %7zu  %-20s %s\n", name.c_str(), e ? e->name.c_str() : "?",
                t.type.c_str(), t.writers.size(), t.readers.size(),
                partitions.empty() ? "(default)" : partitions.c_str(), rate_text.c_str());
  }
  return kExitOk;
}

// --- bioforage echo --------------------------------------------------------------------------

struct EchoOptions {
  std::string topic;
  int domain = 0;
  int robot = -1;
  long long count = 0;   // 0: until stopped
  double timeout_s = 0;  // 0: none
  bool rate = false;
  NetworkFlags net;
  SecureFlags secure;
};

int Echo(const EchoOptions& opt) {
  const TopicEntry* e = FindTopic(opt.topic);
  if (e == nullptr) throw UsageError("TOPIC: no topic '" + opt.topic + "'");
  dds::Participant participant(opt.domain, ObserverOptions(opt.net, opt.secure));
  dds::WaitSet waitset(participant);
  std::unique_ptr<EchoReader> sub = e->subscribe(participant, waitset, opt.robot);
  std::fprintf(stderr, "bioforage echo: %s (%s) on domain %d%s; Ctrl-C stops\n", e->name.c_str(),
               e->dds_name.c_str(), opt.domain,
               opt.robot >= 0 ? (", robot " + std::to_string(opt.robot)).c_str() : "");
  long long printed = 0;
  const double start = NowSeconds();
  double window = start;
  Rate rate;
  while (opt.count == 0 || printed < opt.count) {
    if (StopRequested()) return ExitCodeForSignal(StopSignal());
    if (opt.timeout_s > 0 && NowSeconds() - start > opt.timeout_s) {
      std::fprintf(stderr, "bioforage echo: %lld of %lld samples after %.0f s\n", printed,
                   opt.count, opt.timeout_s);
      return kExitFailure;
    }
    waitset.Wait(std::chrono::milliseconds(100));
    sub->Take([&](const std::string& line, int64_t source) {
      if (opt.rate) {
        rate.Add(source);
      } else if (opt.count == 0 || printed < opt.count) {
        std::printf("%s\n", line.c_str());
        ++printed;
      }
    });
    if (opt.rate && NowSeconds() - window >= 1.0) {
      std::printf("%s: %s\n", e->name.c_str(), rate.Text(NowSeconds() - window).c_str());
      window = NowSeconds();
      rate = Rate{rate.since};
      ++printed;
    }
    std::fflush(stdout);
  }
  return kExitOk;
}

std::vector<std::string> TopicNames() {
  std::vector<std::string> names;
  for (const TopicEntry& e : Topics()) {
    names.push_back(e.name);
    names.push_back(e.dds_name);
  }
  return names;
}

}  // namespace

std::string TopicTableMarkdown() {
  std::string out =
      "| name | DDS topic | type | key | partition | QoS | written by | read by | rate |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const TopicEntry& e : Topics()) {
    out += "| `" + e.name + "` | `" + e.dds_name + "` | `" + e.desc->m_typename + "` | " + e.key +
           " | " + e.partition + " | " + QosText(e.qos) + " | " + e.writers + " | " + e.readers +
           " | " + e.rate + " |\n";
  }
  return out;
}

int TopicsMain(int argc, char** argv) {
  flags::App app(
      "bioforage topics: the topics on a DDS domain with their types, writers, readers and "
      "partitions (read-only: joins as an observer)",
      "bioforage topics");
  CommonFlags common;
  AddCommonFlags(app, "bioforage topics", &common);
  int domain = 0;
  double wait_s = 2.0;
  bool rates = false, markdown = false;
  AddDomainFlag(app, &domain);
  NetworkFlags net;
  AddNetworkFlags(app, &net);
  app.add_option("--wait", wait_s, "How long to listen for discovery (and rates), s")
      ->check(flags::PositiveNumber)
      ->type_name("S")
      ->capture_default_str();
  app.add_flag("--rate", rates, "Also measure each topic's sample rate and latency");
  app.add_flag("--markdown", markdown,
               "Print the topic table of docs/outputs.md (from the code; no DDS) and exit");
  SecureFlags secure;
  AddSecureFlags(app, &secure);
  InstallStopHandlers();
  return RunApp(app, common, argc, argv, [&] {
    if (markdown) {
      std::fputs(TopicTableMarkdown().c_str(), stdout);
      return kExitOk;
    }
    return ListTopics(domain, wait_s, rates, net, secure);
  });
}

int EchoMain(int argc, char** argv) {
  flags::App app(
      "bioforage echo: print each sample of a topic as one line of text, live (read-only: joins "
      "as an observer, never writes)",
      "bioforage echo");
  CommonFlags common;
  AddCommonFlags(app, "bioforage echo", &common);
  EchoOptions opt;
  app.add_option("TOPIC", opt.topic, "The topic: its name for people or its DDS name")
      ->required()
      ->check(flags::IsMember(TopicNames()));
  AddDomainFlag(app, &opt.domain);
  AddNetworkFlags(app, &opt.net);
  app.add_option("--robot", opt.robot,
                 "Only robot N's samples (sensor frames: its partition); default every robot")
      ->check(flags::NonNegativeNumber)
      ->type_name("N");
  app.add_option("--count", opt.count, "Stop after N samples (with --rate: N rate lines); 0 never")
      ->check(flags::NonNegativeNumber)
      ->type_name("N")
      ->capture_default_str();
  app.add_option("--timeout", opt.timeout_s,
                 "Fail (exit 1) if --count samples have not arrived after this long, s; 0 never")
      ->check(flags::NonNegativeNumber)
      ->type_name("S")
      ->capture_default_str();
  app.add_flag("--rate", opt.rate,
               "Print the rate (samples/s) and latency (source timestamp to receipt) every second "
               "instead of the samples");
  AddSecureFlags(app, &opt.secure);
  InstallStopHandlers();
  return RunApp(app, common, argc, argv, [&] { return Echo(opt); });
}

}  // namespace bioforage::cli
