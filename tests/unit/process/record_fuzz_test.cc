// The record reader (core/record_io.h) on hostile bytes: thousands of seeded, deterministic
// mutations of a record (truncations, bit flips, spliced garbage, fake frame headers with huge
// sizes, empty and unknown-kind entries with valid checksums, in both framings) never crash it:
// it reads or refuses (std::runtime_error), every byte is either read or counted skipped, and no
// entry of an unknown kind is passed on. Megabytes of crafted junk frames read in linear time.
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage {
namespace {

std::vector<record::RecordEntry> Entries() {
  std::vector<record::RecordEntry> entries(1);
  entries[0].mutable_header()->set_format("bioforage-record/1");
  entries[0].mutable_header()->mutable_config()->set_robots(3);
  for (int k = 1; k <= 12; ++k) {
    record::RecordEntry poses;
    poses.mutable_poses()->set_tick(10 * k);
    poses.mutable_poses()->set_cycle(k - 1);
    for (int r = 0; r < 3; ++r) {
      record::RobotPose* p = poses.mutable_poses()->add_robot();
      p->set_robot_id(r);
      p->set_x(0.1 * k + r);
    }
    entries.push_back(poses);
    record::RecordEntry cycle;
    cycle.mutable_cycle()->set_cycle(k);
    cycle.mutable_cycle()->set_tick(10 * k + 5);
    entries.push_back(cycle);
  }
  return entries;
}

std::string U32(uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}

std::string Varint(uint64_t v) {
  std::string s;
  for (; v >= 0x80; v >>= 7) s += static_cast<char>((v & 0x7f) | 0x80);
  return s + static_cast<char>(v);
}

std::string RandomBytes(std::mt19937_64& rng, size_t n) {
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

// An entry of a kind this build does not know: a length-delimited field past the oneof's.
std::string UnknownPayload(std::mt19937_64& rng) {
  const uint64_t field = 10 + rng() % 200;  // above the last kind (stall_poses = 9)
  const std::string body = RandomBytes(rng, rng() % 32);
  return Varint((field << 3) | 2) + Varint(body.size()) + body;
}

// A record in one of the two framings, and where each of its entries starts.
struct Sample {
  std::string bytes;
  std::vector<size_t> starts;
};

Sample Record(bool old) {
  Sample s;
  for (const record::RecordEntry& e : Entries()) {
    s.starts.push_back(s.bytes.size());
    s.bytes += old ? Varint(e.ByteSizeLong()) + e.SerializeAsString() : FrameEntry(e);
  }
  return s;
}

// One random change of the bytes; returns what it was.
const char* Mutate(std::mt19937_64& rng, std::string* b) {
  auto at = [&] { return static_cast<size_t>(rng() % (b->size() + 1)); };
  switch (rng() % 5) {
    case 0:
      b->resize(at());
      return "truncation";
    case 1:
      for (int i = 1 + static_cast<int>(rng() % 8); i > 0 && !b->empty(); --i) {
        (*b)[rng() % b->size()] ^= static_cast<char>(1 << (rng() % 8));
      }
      return "bit flips";
    case 2: {
      const size_t p = at();
      const uint32_t sizes[] = {static_cast<uint32_t>(b->size() - p), kRecordMaxEntry, 0xFFFFFFFFu,
                                static_cast<uint32_t>(rng())};
      b->insert(p, std::string(kRecordMagic, 4) + U32(sizes[rng() % 4]) + U32(rng()));
      return "fake frame header";
    }
    case 3:
      b->insert(at(), RandomBytes(rng, 1 + rng() % 64));
      return "garbage";
    default: {
      const size_t p = at();
      for (int i = 0; i < 8; ++i) b->insert(p, kRecordMagic, 4);
      return "magics";
    }
  }
}

// Reads `bytes` from `path`: a refusal (runtime_error) is fine; any other outcome must account
// for every byte and pass on only entries of known kinds. Returns the entries passed on (-1:
// refused).
int64_t CheckRead(const std::string& path, const std::string& bytes, RecordReadStats* stats) {
  testing::WriteFile(path, bytes);
  int64_t passed = 0;
  bool whole = false;
  try {
    whole = ReadRecord(
        path,
        [&](const record::RecordEntry& e) {
          EXPECT_NE(e.entry_case(), record::RecordEntry::ENTRY_NOT_SET);
          ++passed;
        },
        stats);
  } catch (const std::runtime_error&) {
    return -1;
  }
  EXPECT_EQ(stats->bytes_read + stats->bytes_skipped, static_cast<int64_t>(bytes.size()));
  EXPECT_EQ(passed, stats->entries);
  EXPECT_EQ(whole, stats->bytes_skipped == 0);
  return passed;
}

TEST(RecordFuzzTest, RandomMutationsNeverCrash) {
  testing::ScratchDir dir("record_fuzz");
  const std::string path = dir.path() + "/run.pb";
  std::mt19937_64 rng(20240601);
  int refused = 0, partial = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string bytes = Record(i % 4 == 0).bytes;
    std::string what;
    for (int m = 1 + static_cast<int>(rng() % 3); m > 0; --m)
      what += std::string(Mutate(rng, &bytes)) + ", ";
    SCOPED_TRACE("case " + std::to_string(i) + ": " + what);
    RecordReadStats stats;
    const int64_t passed = CheckRead(path, bytes, &stats);
    refused += passed < 0;
    partial += passed >= 0 && stats.bytes_skipped > 0;
    if (::testing::Test::HasFailure()) return;
  }
  std::printf("3000 mutated records: %d refused, %d read with bytes skipped\n", refused, partial);
}

// An empty entry or one of an unknown kind, checksummed, between two entries: skipped and
// counted, the entries around it all read.
TEST(RecordFuzzTest, EmptyAndUnknownEntriesAreSkippedAndCounted) {
  testing::ScratchDir dir("record_fuzz");
  const std::string path = dir.path() + "/run.pb";
  std::mt19937_64 rng(7);
  const int64_t all = static_cast<int64_t>(Entries().size());
  for (int i = 0; i < 1000; ++i) {
    const bool old = i % 2 == 1;
    Sample s = Record(old);
    const std::string payload = i % 3 == 0 ? std::string() : UnknownPayload(rng);
    const std::string inserted =
        old ? Varint(payload.size()) + payload : testing::RecordFrame(payload);
    s.bytes.insert(s.starts[1 + rng() % (s.starts.size() - 1)], inserted);
    SCOPED_TRACE("case " + std::to_string(i));
    RecordReadStats stats;
    EXPECT_EQ(CheckRead(path, s.bytes, &stats), all);
    EXPECT_EQ(stats.unknown_entries, 1);
    EXPECT_EQ(stats.bytes_skipped, static_cast<int64_t>(inserted.size()));
    EXPECT_NE(stats.why.find("no kind this build knows"), std::string::npos) << stats.why;
    if (::testing::Test::HasFailure()) return;
  }
}

// 4 MB of junk after a header: fake frame headers with bad checksums, each claiming a size that
// reaches to the end of the file, `gap` junk bytes apart, and an intact entry every `every` bytes
// (0: none; over 1 KB, so its checksum is found from the prefix CRCs). Read in well under 5 s,
// every intact entry found.
double TimeJunk(const std::string& path, size_t gap, size_t every) {
  constexpr size_t kSize = 4u << 20;
  std::string bytes = FrameEntry(Entries()[0]);
  record::RecordEntry good;
  good.mutable_cycle()->set_cycle(1);
  for (int r = 0; r < 200; ++r) good.mutable_cycle()->add_distance_m(0.5 * r);  // > 1 KB
  int64_t goods = 1;
  size_t next_good = every;
  std::vector<size_t> fakes;
  while (bytes.size() + kRecordFrameHeader < kSize) {
    if (every > 0 && bytes.size() >= next_good) {
      bytes += FrameEntry(good);
      ++goods;
      next_good += every;
    }
    fakes.push_back(bytes.size());
    bytes += std::string(kRecordMagic, 4) + U32(0) + U32(0xBADC0DE) + std::string(gap, 'x');
  }
  for (size_t p : fakes) {  // each claims the rest of the file
    bytes.replace(p + 4, 4, U32(static_cast<uint32_t>(bytes.size() - p - kRecordFrameHeader)));
  }
  const auto t0 = std::chrono::steady_clock::now();
  RecordReadStats stats;
  EXPECT_EQ(CheckRead(path, bytes, &stats), goods);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu bytes of junk frames %zu bytes apart, an intact entry every %zu: %.3f s\n",
              bytes.size(), gap, every, s);
  EXPECT_LT(s, 5.0);
  return s;
}

TEST(RecordFuzzTest, JunkFramesReadInLinearTime) {
  testing::ScratchDir dir("record_fuzz");
  const std::string path = dir.path() + "/run.pb";
  TimeJunk(path, 0, 0);
  TimeJunk(path, 5, 0);
  TimeJunk(path, 0, 64 << 10);
}

}  // namespace
}  // namespace bioforage
