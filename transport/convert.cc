#include "transport/convert.h"

#include <vector>

namespace bioforage::convert {
namespace {

template <typename Out, typename Seq>
std::vector<Out> ToVector(const Seq& seq) {
  return std::vector<Out>(seq._buffer, seq._buffer + seq._length);
}

// A sequence that borrows `v` for one write; dds_write does not change the buffer.
template <typename Seq, typename V>
void BorrowConst(Seq* seq, const V& v) {
  dds::Borrow(seq, const_cast<V&>(v));
}

}  // namespace

void FromSample(const bioforage_msg_SensorFrame& f, SensorFrameMsg* out) {
  SensorFrameMsg& m = *out;
  m.robot = f.robot_id;
  m.cycle = f.cycle;
  m.finished = f.finished;
  SensorData& s = m.data;
  s.tick = f.tick;
  s.sim_time = f.sim_time;
  s.width = f.width;
  s.height = f.height;
  s.rgb.assign(f.image._buffer, f.image._buffer + f.image._length);  // reuses the capacity
  for (int i = 0; i < 3; ++i) {
    s.range_m[i] = f.range_m[i];
    s.contact[i] = f.contact[i];
  }
  s.ground_colour = f.ground_colour;
}

SensorFrameMsg FromSample(const bioforage_msg_SensorFrame& f) {
  SensorFrameMsg m;
  FromSample(f, &m);
  return m;
}

MotorCommandMsg FromSample(const bioforage_msg_MotorCommand& c) {
  return MotorCommandMsg{c.robot_id, c.tick, WheelSpeeds{c.left_mps, c.right_mps}};
}

TargetStateMsg FromSample(const bioforage_msg_TargetState& t) {
  return TargetStateMsg{t.tick,          t.cycle,        t.active_target,
                        t.active_colour, t.sequence_pos, t.finished};
}

RewardMsg FromSample(const bioforage_msg_Reward& r) {
  return RewardMsg{r.cycle, r.tick, r.sim_time, r.rw_time};
}

TargetContactMsg FromSample(const bioforage_msg_TargetContact& c) {
  return TargetContactMsg{c.tick, c.robot_id, c.target, c.colour, c.cycle};
}

void FromSample(const bioforage_msg_WorldState& s, WorldStateMsg* out) {
  WorldStateMsg& m = *out;
  m.tick = s.tick;
  m.sim_time = s.sim_time;
  m.active_target = s.active_target;
  m.robots.resize(s.robots._length);  // reuses the capacity
  for (uint32_t i = 0; i < s.robots._length; ++i) {
    const bioforage_msg_RobotState& r = s.robots._buffer[i];
    m.robots[i] =
        RobotStateMsg{r.robot_id, Pose2{r.pose.x, r.pose.y, r.pose.theta}, r.travelled_m, r.alive};
  }
  m.on_target.assign(s.on_target._buffer, s.on_target._buffer + s.on_target._length);
}

WorldStateMsg FromSample(const bioforage_msg_WorldState& s) {
  WorldStateMsg m;
  FromSample(s, &m);
  return m;
}

TelemetryMsg FromSample(const bioforage_msg_AgentTelemetry& t) {
  TelemetryMsg m;
  m.robot = t.robot_id;
  m.cycle = t.cycle;
  m.tick = t.tick;
  m.colours = ToVector<int>(t.colours);
  m.thresholds = ToVector<float>(t.thresholds);
  m.spikes = ToVector<uint32_t>(t.spikes);
  m.retrieved = ToVector<int>(t.retrieved);
  return m;
}

void Write(const dds::Writer<bioforage_msg_SensorFrame>& w, int robot, int cycle, bool finished,
           const SensorData& s) {
  bioforage_msg_SensorFrame f{};
  f.robot_id = robot;
  f.tick = s.tick;
  f.sim_time = s.sim_time;
  f.cycle = cycle;
  f.finished = finished;
  f.width = static_cast<uint16_t>(s.width);
  f.height = static_cast<uint16_t>(s.height);
  BorrowConst(&f.image, s.rgb);
  for (int i = 0; i < 3; ++i) {
    f.range_m[i] = s.range_m[i];
    f.contact[i] = s.contact[i];
  }
  f.ground_colour = static_cast<int16_t>(s.ground_colour);
  w.Write(f);
}

void Write(const dds::Writer<bioforage_msg_MotorCommand>& w, const MotorCommandMsg& m) {
  bioforage_msg_MotorCommand c{};
  c.robot_id = m.robot;
  c.tick = m.tick;
  c.left_mps = m.speeds.left;
  c.right_mps = m.speeds.right;
  w.Write(c);
}

void Write(const dds::Writer<bioforage_msg_TargetState>& w, const TargetStateMsg& m) {
  bioforage_msg_TargetState t{};
  t.tick = m.tick;
  t.cycle = m.cycle;
  t.active_target = m.active_target;
  t.active_colour = static_cast<int16_t>(m.active_colour);
  t.sequence_pos = m.sequence_pos;
  t.finished = m.finished;
  w.Write(t);
}

void Write(const dds::Writer<bioforage_msg_Reward>& w, const RewardMsg& m) {
  bioforage_msg_Reward r{};
  r.cycle = m.cycle;
  r.tick = m.tick;
  r.sim_time = m.sim_time;
  r.rw_time = m.rw_time_s;
  w.Write(r);
}

void Write(const dds::Writer<bioforage_msg_TargetContact>& w, const TargetContactMsg& m) {
  bioforage_msg_TargetContact c{};
  c.tick = m.tick;
  c.robot_id = m.robot;
  c.target = m.target;
  c.colour = static_cast<int16_t>(m.colour);
  c.cycle = m.cycle;
  w.Write(c);
}

void Write(const dds::Writer<bioforage_msg_WorldState>& w, const WorldStateMsg& m) {
  bioforage_msg_WorldState ws{};
  ws.tick = m.tick;
  ws.sim_time = m.sim_time;
  ws.active_target = m.active_target;
  // Scratch kept from one tick to the next, so a write allocates nothing once it has grown.
  thread_local std::vector<bioforage_msg_RobotState> robots;
  thread_local std::vector<int32_t> on;
  robots.resize(m.robots.size());
  for (size_t i = 0; i < m.robots.size(); ++i) {
    const RobotStateMsg& r = m.robots[i];
    robots[i].robot_id = r.robot;
    robots[i].pose = {r.pose.x, r.pose.y, r.pose.theta};
    robots[i].travelled_m = r.travelled_m;
    robots[i].alive = r.alive;
  }
  on.assign(m.on_target.begin(), m.on_target.end());
  dds::Borrow(&ws.robots, robots);
  dds::Borrow(&ws.on_target, on);
  w.Write(ws);
}

void Write(const dds::Writer<bioforage_msg_AgentTelemetry>& w, const TelemetryMsg& m) {
  std::vector<int16_t> colours(m.colours.begin(), m.colours.end());
  std::vector<int16_t> retrieved(m.retrieved.begin(), m.retrieved.end());
  bioforage_msg_AgentTelemetry t{};
  t.robot_id = m.robot;
  t.cycle = m.cycle;
  t.tick = m.tick;
  dds::Borrow(&t.colours, colours);
  BorrowConst(&t.thresholds, m.thresholds);
  BorrowConst(&t.spikes, m.spikes);
  dds::Borrow(&t.retrieved, retrieved);
  w.Write(t);
}

}  // namespace bioforage::convert
