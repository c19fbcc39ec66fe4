// The topic of bench_pingpong's fixed-size frame (idl/bioforage_bench.idl), for the
// shared-memory trial (docs/performance.md, section 3): the SensorFrame's QoS and partition on a
// topic of its own, read and written by bench_pingpong only. Link bioforage_bench_idl.
#ifndef BIOFORAGE_TRANSPORT_BENCH_TOPICS_H_
#define BIOFORAGE_TRANSPORT_BENCH_TOPICS_H_

#include <bioforage_bench.h>

#include "transport/topics.h"

namespace bioforage::topics {

// bench_pingpong ping -> pong I, partition RobotPartition(I), the lockstep QoS of SensorFrame.
struct FixedFrameTopic {
  using Sample = bioforage_bench_FixedFrame;
  static constexpr const char* kName = "bioforage_bench_FixedFrame";
  static const dds_topic_descriptor_t* Descriptor() { return &bioforage_bench_FixedFrame_desc; }
  static dds::QosSpec Qos(int robot) { return SensorFrameQos(robot); }
};

}  // namespace bioforage::topics

#endif  // BIOFORAGE_TRANSPORT_BENCH_TOPICS_H_
