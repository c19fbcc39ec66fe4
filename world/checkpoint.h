// The world's checkpoint (core/proto/world_checkpoint.proto): what a restarted world needs to go
// on with the run (poses, wheel speeds, travelled distances, liveness, active target, tick). The
// world writes one at tick 0 and at each Rw; `world --resume` reads it (docs/faults.md).
#ifndef BIOFORAGE_WORLD_CHECKPOINT_H_
#define BIOFORAGE_WORLD_CHECKPOINT_H_

#include <optional>
#include <string>

#include "core/proto/world_checkpoint.pb.h"
#include "world/world_sim.h"

namespace bioforage::world {

// The checkpoint of `sim` now, `cycle` Rw completed.
WorldCheckpoint MakeCheckpoint(const WorldSim& sim, int cycle);
// Puts every robot of the checkpoint back (pose, wheels, travelled, enabled, present), the tick
// and the active target. Throws std::invalid_argument if it is not of this config (seed, robots).
void ApplyCheckpoint(const WorldCheckpoint& checkpoint, WorldSim* sim);

// Writes it atomically (core/util/atomic_file.h); throws std::runtime_error.
void SaveCheckpoint(const std::string& path, const WorldCheckpoint& checkpoint);
// Reads it; nullopt if there is no such file; throws std::runtime_error naming the file if it
// cannot be read or parsed.
std::optional<WorldCheckpoint> LoadCheckpoint(const std::string& path);

}  // namespace bioforage::world

#endif  // BIOFORAGE_WORLD_CHECKPOINT_H_
