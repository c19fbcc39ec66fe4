// A run's record (run.pb) as an MCAP file that Foxglove opens without any configuration
// (`bioforage record RECORD --mcap OUT`, `bioforage run --mcap`; docs/outputs.md, "run.mcap").
// Each channel is in JSON with a JSON Schema (app/cli/foxglove_schemas.h), each message at its
// own sim time (ns from the start of the run):
//
//   /scene               foxglove.SceneUpdate      the arena, the targets (the active one raised
//                                                  and labelled) and the robots; at the first pose
//                                                  and whenever the active target or a robot's
//                                                  liveness changes
//   /tf                  foxglove.FrameTransforms  every robot's pose (arena -> robotN) and its
//                                                  camera (robotN -> robotN/camera), per pose
//   /robotN/camera       foxglove.RawImage         robot N's camera frame (rgb8), per pose
//   /robotN/thresholds   bioforage.Thresholds      robot N's thresholds per colour, per Rw
//   /rw                  bioforage.Rw              each Rw: its cycle, Rw time and space
//   /events              foxglove.Log              retrievals, Rw, faults, liveness, the end
//
// The record holds no images: each camera frame is rendered again from the recorded poses by
// the world's own camera (world/camera.h, pure and cheap), so there is one per recorded pose,
// every timing.record_pose_every ticks.
#ifndef BIOFORAGE_CLI_RECORD_MCAP_H_
#define BIOFORAGE_CLI_RECORD_MCAP_H_

#include <cstdint>
#include <map>
#include <string>

#include "core/record_io.h"

namespace bioforage::cli {

// What ExportMcap wrote.
struct McapExport {
  std::map<std::string, int64_t> messages;  // per topic
  int64_t total = 0;                        // messages
  uint32_t chunks = 0;
  uint64_t bytes = 0;
  RecordReadStats read;  // what the read of the record skipped
  bool complete = true;  // the whole record was read
};

// Writes the record at `record_path` as MCAP to `mcap_path`, streaming (memory bounded by one
// chunk). Throws std::runtime_error if the record is not one (ReadRecord) or the file cannot be
// written; the file is then removed.
McapExport ExportMcap(const std::string& record_path, const std::string& mcap_path);

// "wrote PATH: N messages in C chunks (B bytes): /scene 5, /tf 812, ..."
std::string DescribeExport(const std::string& mcap_path, const McapExport& e);

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_RECORD_MCAP_H_
