// Conversions between the DDS samples of idl/bioforage.idl and the plain structs of
// core/messages.h, one pair per topic, used by every node. From*: a sample into a plain struct
// (copies; the out-parameter forms, for what arrives every tick, reuse the struct's storage, so a
// node that keeps its struct allocates nothing per tick). Write: a plain struct out through a
// writer (the sample borrows the struct's storage for the duration of the write).
#ifndef BIOFORAGE_TRANSPORT_CONVERT_H_
#define BIOFORAGE_TRANSPORT_CONVERT_H_

#include "core/messages.h"
#include "transport/topics.h"

namespace bioforage::convert {

SensorFrameMsg FromSample(const bioforage_msg_SensorFrame& s);
void FromSample(const bioforage_msg_SensorFrame& s, SensorFrameMsg* out);
MotorCommandMsg FromSample(const bioforage_msg_MotorCommand& s);
TargetStateMsg FromSample(const bioforage_msg_TargetState& s);
RewardMsg FromSample(const bioforage_msg_Reward& s);
TargetContactMsg FromSample(const bioforage_msg_TargetContact& s);
WorldStateMsg FromSample(const bioforage_msg_WorldState& s);
void FromSample(const bioforage_msg_WorldState& s, WorldStateMsg* out);
TelemetryMsg FromSample(const bioforage_msg_AgentTelemetry& s);

// The frame of `data` for `robot`, with the cycle and finished flag of the tick.
void Write(const dds::Writer<bioforage_msg_SensorFrame>& w, int robot, int cycle, bool finished,
           const SensorData& data);
void Write(const dds::Writer<bioforage_msg_MotorCommand>& w, const MotorCommandMsg& m);
void Write(const dds::Writer<bioforage_msg_TargetState>& w, const TargetStateMsg& m);
void Write(const dds::Writer<bioforage_msg_Reward>& w, const RewardMsg& m);
void Write(const dds::Writer<bioforage_msg_TargetContact>& w, const TargetContactMsg& m);
void Write(const dds::Writer<bioforage_msg_WorldState>& w, const WorldStateMsg& m);
void Write(const dds::Writer<bioforage_msg_AgentTelemetry>& w, const TelemetryMsg& m);

}  // namespace bioforage::convert

#endif  // BIOFORAGE_TRANSPORT_CONVERT_H_
