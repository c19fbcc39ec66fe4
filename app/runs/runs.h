// Run ids, the alpha and sequence notation in them, and shards (--shard i/n, a Slurm campaign's
// shard folders).
#ifndef BIOFORAGE_APP_RUNS_RUNS_H_
#define BIOFORAGE_APP_RUNS_RUNS_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/proto/config.pb.h"

namespace bioforage::campaign {

// "A1-r3-BYRV-a1.0-s1". Characters other than letters, digits, '_' and '.' in the arena name
// become '_'.
std::string RunId(const std::string& arena, int robots, const std::string& sequence, double alpha,
                  uint64_t seed);
// Shortest decimal that reads back as v, always with a '.': 1 -> "1.0", 0.5 -> "0.5".
std::string FormatAlpha(double alpha);
// The short name of an LTM reading (config::Brain::LtmMode) in run ids and reports: "ramp",
// "off", "count"; "" for the default reading, LTM_LOSS_HISTORY (and for -1, the arena config's).
std::string LtmReadingName(int ltm_mode);
// The run-id suffix of a reading: "-ramp", "-ltmoff", "-count", or "".
std::string LtmSuffix(int ltm_mode);
// "B-Y-R-V".
std::string NormalisedSequence(const std::vector<config::Colour>& colours);

// --shard i/n: the runs with index % n == i.
struct Shard {
  int index = 0;
  int count = 1;
};
// "i/n" with 0 <= i < n; throws std::invalid_argument otherwise.
Shard ParseShard(const std::string& text);
std::vector<size_t> ShardIndices(size_t total, const Shard& shard);

// The shard folders of a Slurm campaign's folder OUT (OUT/shards/*/ with runs/, written by
// app/campaign/slurm.h), by shard number; empty if OUT has none.
std::vector<std::string> ShardFolders(const std::string& out_dir);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_RUNS_RUNS_H_
