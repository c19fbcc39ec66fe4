// bench_pingpong: the bare DDS round trip of one lockstep tick, between two processes, with the
// project's own transport: the loopback Cyclone config of transport/dds.h, the SensorFrame and
// MotorCommand topics with their QoS and partition (transport/topics.h), a frame of the config's
// camera size, and the same waitset wake-up as the nodes. `ping` plays the world (writes frame k,
// waits for command k), `pong` an agent (answers each frame). No physics, no perception: what
// is left is the floor under a tick. `bioforage bench` starts both.
//
//   bench_pingpong pong --domain D
//   bench_pingpong ping --domain D [--count N] [--warmup W]
//       prints one line: "rtt_us MEDIAN p10 P10 p90 P90 n N" (a full round trip, microseconds)
//
// The batching trial (docs/performance.md): with --agents A, ping plays a world of A
// robots and waits for A pongs (`pong --id I`, I < A) to answer each tick; by default it writes
// one frame per robot, each in its robot's partition (what the world does); with --batched it
// writes one sample per tick holding all A frames, which every pong reads.
//
// The shared-memory trial (docs/performance.md, section 3), the same flags on ping and pongs:
// `--frame fixed` sends the bench's fixed-size FixedFrame (idl/bioforage_bench.idl: the frame
// with `octet image[6144]` for its sequence) instead of the contract's SensorFrame; `--shm` turns
// on Cyclone's shared memory (iceoryx): the ping starts iceoryx's daemon `iox-roudi` as its child
// before it joins the domain and stops it at the end (the pongs wait for it to come up), and
// writes each FixedFrame into a sample Cyclone lends it in shared memory (dds_loan_sample). Both
// roles say "skipped" and exit 0 when iox-roudi is not installed (Debian package iceoryx).
//
// Reads / writes: bioforage_SensorFrame (or bioforage_bench_FixedFrame with --frame fixed) and
// bioforage_MotorCommand (partition robot<I>; with --batched the frames all in partition robot0).
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/util/clock.h"
#include "process/child.h"
#include "process/flags.h"
#include "process/signals.h"
#include "transport/bench_topics.h"
#include "transport/convert.h"

namespace bioforage {
namespace {

using std::chrono::milliseconds;

SensorData Frame(const config::Experiment& cfg) {
  SensorData f;
  f.width = cfg.sensors().camera_width_px();
  f.height = cfg.sensors().camera_height_px();
  f.rgb.assign(static_cast<size_t>(f.width) * f.height * 3, 128);
  return f;
}

struct Trial {
  int agents = 1;        // pongs answering each tick
  bool batched = false;  // one frames sample for all of them
  bool fixed = false;    // the bench's fixed-size FixedFrame instead of SensorFrame
  bool shm = false;      // Cyclone's shared memory (iceoryx)
};

dds::ParticipantOptions Options(const Trial& trial) {
  dds::ParticipantOptions options;
  options.shared_memory = trial.shm;
  return options;
}

// Robot r's endpoint of topic Tr, in r's partition. Under --shm each robot's frames and commands
// have a topic of their own (name + "_robot<r>"): Cyclone 0.10.2's iceoryx path ignores
// partitions (its iceoryx service is the type and topic name), so a reader would otherwise get
// every robot's samples.
template <typename Tr>
struct TopicOf {
  TopicOf(const dds::Participant& p, int robot, const Trial& trial)
      : topic(p, Tr::Descriptor(),
              trial.shm ? std::string(Tr::kName) + "_robot" + std::to_string(robot) : Tr::kName) {}
  dds::Topic<typename Tr::Sample> topic;
};
template <typename Tr>
struct Out : TopicOf<Tr> {
  Out(const dds::Participant& p, int robot, const Trial& trial)
      : TopicOf<Tr>(p, robot, trial), writer(p, this->topic, Tr::Qos(robot)) {}
  dds::Writer<typename Tr::Sample> writer;
};
template <typename Tr>
struct In : TopicOf<Tr> {
  In(const dds::Participant& p, int robot, const Trial& trial)
      : TopicOf<Tr>(p, robot, trial), reader(p, this->topic, Tr::Qos(robot)) {}
  dds::Reader<typename Tr::Sample> reader;
};

// Under shared memory a sample that comes before its writer is discovered is dropped (Cyclone
// knows no such writer), transient-local history included; so a pong first waits for the ping's
// frame writer, then says hello every 100 ms until the first frame comes.
template <typename FrameTopic>
int Pong(int domain, int id, const Trial& trial) {
  dds::Participant participant(domain, Options(trial));
  In<FrameTopic> frames(participant, trial.batched ? 0 : id, trial);
  Out<topics::MotorCommandTopic> commands(participant, id, trial);
  const double deadline = NowSeconds() + 60.0;
  while (frames.reader.MatchedWriters() == 0 && NowSeconds() < deadline && !StopRequested()) {
    frames.reader.Wait(milliseconds(20));
  }
  bool started = false;
  while (!StopRequested() && NowSeconds() < deadline) {
    if (!started) convert::Write(commands.writer, MotorCommandMsg{id, -1, WheelSpeeds{}});
    frames.reader.Wait(milliseconds(started ? 200 : 100));
    bool finished = false;
    frames.reader.TakeAll([&](const typename FrameTopic::Sample* f, const dds::SampleInfo&) {
      if (f == nullptr) return;
      started = true;
      if (f->finished) finished = true;
      convert::Write(commands.writer, MotorCommandMsg{id, f->tick, WheelSpeeds{}});
    });
    if (finished) return kExitOk;
  }
  return kExitFailure;
}

// The ping's readers of every pong's commands, one per robot, on one waitset.
class Commands {
 public:
  Commands(const dds::Participant& participant, const Trial& trial) : waitset_(participant) {
    for (int r = 0; r < trial.agents; ++r) {
      readers_.push_back(std::make_unique<In<topics::MotorCommandTopic>>(participant, r, trial));
      waitset_.Attach(readers_.back()->reader);
    }
  }
  // Waits until every pong has answered `tick` (-1: the hello) or, with kGone, until every
  // pong's writer has gone (the pongs have left); false after `timeout_s`.
  static constexpr long long kGone = -2;
  bool Await(long long tick, double timeout_s) {
    using Command = bioforage_msg_MotorCommand;
    std::vector<bool> done(readers_.size(), false);
    size_t answered = 0;
    for (const double until = NowSeconds() + timeout_s; answered < readers_.size();) {
      if (StopRequested() || NowSeconds() > until) return false;
      waitset_.Wait(milliseconds(100));
      for (size_t r = 0; r < readers_.size(); ++r) {
        auto& reader = readers_[r]->reader;
        reader.TakeAll([&](const Command* c, const dds::SampleInfo& info) {
          const bool hit = tick == kGone ? reader.GoneInstanceKey(info).has_value()
                                         : c != nullptr && c->tick == tick;
          if (hit && !done[r]) done[r] = true, ++answered;
        });
      }
    }
    return true;
  }

 private:
  dds::WaitSet waitset_;
  std::vector<std::unique_ptr<In<topics::MotorCommandTopic>>> readers_;
};

// The frames ping writes: the contract's SensorFrame, or the bench's FixedFrame.
template <typename FrameTopic>
class FrameWriters;

template <>
class FrameWriters<topics::SensorFrameTopic> {
 public:
  FrameWriters(const dds::Participant& participant, const config::Experiment& cfg,
               const Trial& trial)
      : frame_(Frame(cfg)) {
    const int writers = trial.batched ? 1 : trial.agents;
    if (trial.batched) frame_.rgb.resize(frame_.rgb.size() * trial.agents, 128);
    for (int r = 0; r < writers; ++r) {
      writers_.push_back(std::make_unique<Out<topics::SensorFrameTopic>>(participant, r, trial));
    }
  }
  void Write(long long tick, bool finished) {
    frame_.tick = tick;
    for (int r = 0; r < static_cast<int>(writers_.size()); ++r) {
      convert::Write(writers_[r]->writer, r, 0, finished, frame_);
    }
  }
  void AwaitAcks() const {
    for (const auto& w : writers_) w->writer.WaitForAcks(std::chrono::seconds(2));
  }
  size_t sample_bytes() const { return frame_.rgb.size(); }

 private:
  SensorData frame_;
  std::vector<std::unique_ptr<Out<topics::SensorFrameTopic>>> writers_;
};

template <>
class FrameWriters<topics::FixedFrameTopic> {
 public:
  using Sample = bioforage_bench_FixedFrame;
  FrameWriters(const dds::Participant& participant, const config::Experiment& cfg,
               const Trial& trial)
      : kept_(std::make_unique<Sample>()) {
    const SensorData f = Frame(cfg);
    if (f.rgb.size() != sizeof(kept_->image)) {
      throw std::invalid_argument("--frame fixed: the camera's frame has " +
                                  std::to_string(f.rgb.size()) + " bytes, FixedFrame holds " +
                                  std::to_string(sizeof(kept_->image)));
    }
    *kept_ = Sample{};
    kept_->width = static_cast<uint16_t>(f.width);
    kept_->height = static_cast<uint16_t>(f.height);
    std::memcpy(kept_->image, f.rgb.data(), sizeof(kept_->image));
    for (int r = 0; r < trial.agents; ++r) {
      writers_.push_back(std::make_unique<Out<topics::FixedFrameTopic>>(participant, r, trial));
    }
  }
  // Each frame goes into a sample lent in shared memory where Cyclone lends one (the copy stands
  // for the world's camera drawing into it), else it is written from the kept sample.
  void Write(long long tick, bool finished) {
    for (int r = 0; r < static_cast<int>(writers_.size()); ++r) {
      const dds::Writer<Sample>& w = writers_[r]->writer;
      Sample* s = w.Loan();
      if (s != nullptr) {
        std::memcpy(s, kept_.get(), sizeof(Sample));
        ++loaned_;
      } else {
        s = kept_.get();
      }
      s->robot_id = r;
      s->tick = tick;
      s->finished = finished;
      w.Write(*s);
    }
  }
  void AwaitAcks() const {
    for (const auto& w : writers_) w->writer.WaitForAcks(std::chrono::seconds(2));
  }
  size_t sample_bytes() const { return sizeof(kept_->image); }
  long long loaned() const { return loaned_; }

 private:
  std::unique_ptr<Sample> kept_;
  std::vector<std::unique_ptr<Out<topics::FixedFrameTopic>>> writers_;
  long long loaned_ = 0;
};

template <typename FrameTopic>
int Ping(int domain, int count, int warmup, const Trial& trial) {
  const config::Experiment cfg = LoadConfigOrDefault("");
  dds::Participant participant(domain, Options(trial));
  FrameWriters<FrameTopic> frames(participant, cfg, trial);
  Commands commands(participant, trial);
  // The pongs' hellos: discovery is done both ways.
  if (!commands.Await(-1, 30.0)) {
    std::fprintf(stderr, "bench_pingpong: not all %d pongs on domain %d after 30 s\n", trial.agents,
                 domain);
    return kExitFailure;
  }
  std::vector<double> rtt;
  rtt.reserve(count);
  for (int k = 0; k < warmup + count; ++k) {
    const double t0 = NowSeconds();
    frames.Write(k, false);
    if (!commands.Await(k, 5.0)) {
      std::fprintf(stderr, "bench_pingpong: not every answer to tick %d\n", k);
      return kExitFailure;
    }
    if (k >= warmup) rtt.push_back(1e6 * (NowSeconds() - t0));
  }
  frames.Write(warmup + count, true);  // the pongs may go
  frames.AwaitAcks();
  // Under --shm the pongs leave iceoryx before its daemon is stopped.
  if (trial.shm) commands.Await(Commands::kGone, 5.0);
  std::sort(rtt.begin(), rtt.end());
  auto at = [&](double q) { return rtt[static_cast<size_t>(q * (rtt.size() - 1))]; };
  std::printf("rtt_us %.1f p10 %.1f p90 %.1f n %zu bytes %zu\n", at(0.5), at(0.1), at(0.9),
              rtt.size(), frames.sample_bytes());
  if constexpr (std::is_same_v<FrameTopic, topics::FixedFrameTopic>) {
    std::printf("frames lent in shared memory: %lld of %lld\n", frames.loaned(),
                static_cast<long long>(warmup + count + 1) * trial.agents);
  }
  return kExitOk;
}

// The ping's iceoryx daemon for --shm, its output into the ping's. An iox-roudi that ends within
// half a second (another one holds the machine's iceoryx) is an error.
Child StartRoudi() {
  Child roudi = Child::Spawn({"iox-roudi"});
  if (roudi.Wait(milliseconds(500))) {
    throw std::runtime_error("--shm: iox-roudi ended at once (" + DescribeStatus(roudi.status()) +
                             "; is another iox-roudi running?)");
  }
  return roudi;
}

int Run(const std::string& role, int domain, int count, int warmup, int id, const Trial& trial) {
  if (trial.shm && !FindProgram("iox-roudi")) {
    std::printf(
        "skipped: --shm needs iceoryx's daemon iox-roudi (Debian package iceoryx), not in PATH\n");
    return kExitOk;
  }
  if (role == "pong") {
    return trial.fixed ? Pong<topics::FixedFrameTopic>(domain, id, trial)
                       : Pong<topics::SensorFrameTopic>(domain, id, trial);
  }
  Child roudi;
  if (trial.shm) roudi = StartRoudi();
  const int rc = trial.fixed ? Ping<topics::FixedFrameTopic>(domain, count, warmup, trial)
                             : Ping<topics::SensorFrameTopic>(domain, count, warmup, trial);
  std::fflush(stdout);
  if (roudi.valid()) {
    // iox-roudi ends by sending SIGTERM to every process still registered with it, this one
    // included (an iceoryx 2.0 runtime stays registered until its process exits): ignored here.
    std::signal(SIGTERM, SIG_IGN);
    roudi.Stop(milliseconds(3000));
  }
  return rc;
}

}  // namespace
}  // namespace bioforage

int main(int argc, char** argv) {
  using namespace bioforage;
  flags::App app("bench_pingpong: the bare DDS round trip of one lockstep tick", "bench_pingpong");
  CommonFlags common;
  AddCommonFlags(app, "bench_pingpong", &common);
  std::string role;
  int domain = 0, count = 2000, warmup = 200, id = 0;
  Trial trial;
  app.add_option("role", role, "ping (the world's side, prints the figures) or pong")
      ->required()
      ->check(flags::IsMember({"ping", "pong"}));
  AddDomainFlag(app, &domain);
  app.add_option("--count", count, "Round trips measured")
      ->check(flags::PositiveNumber)
      ->capture_default_str();
  app.add_option("--warmup", warmup, "Round trips before measuring")
      ->check(flags::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--agents", trial.agents, "ping: pongs that answer each tick (ids 0..A-1)")
      ->check(flags::Range(1, 256))
      ->capture_default_str();
  app.add_option("--id", id, "pong: its robot id (partition robot<ID>)")
      ->check(flags::Range(0, 255))
      ->capture_default_str();
  app.add_flag("--batched", trial.batched,
               "One frames sample per tick for every pong instead of one per robot (both roles)");
  std::string frame = "sequence";
  app.add_option("--frame", frame,
                 "sequence: the contract's SensorFrame; fixed: the bench's fixed-size FixedFrame "
                 "(both roles)")
      ->check(flags::IsMember({"sequence", "fixed"}))
      ->capture_default_str();
  app.add_flag("--shm", trial.shm,
               "Cyclone's shared memory (iceoryx); ping starts and stops iox-roudi (both roles)");
  return RunApp(app, common, argc, argv, [&] {
    trial.fixed = frame == "fixed";
    if (trial.fixed && trial.batched) {
      std::fprintf(stderr, "bench_pingpong: --batched needs --frame sequence\n");
      return kExitBadInput;
    }
    InstallStopHandlers();
    return Run(role, domain, count, warmup, id, trial);
  });
}
