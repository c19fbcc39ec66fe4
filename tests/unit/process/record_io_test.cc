// The record framing (core/record_io.h): protobuf's delimited-message format, byte for byte the
// framing of the records written before it (a varint size, then the entry), so old records read;
// a truncated tail is reported with how many bytes were skipped.
#include "core/record_io.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "tests/util/test_util.h"

namespace bioforage {
namespace {

record::RecordEntry Header() {
  record::RecordEntry e;
  e.mutable_header()->set_format("bioforage-record/1");
  e.mutable_header()->mutable_config()->set_robots(3);
  return e;
}

record::RecordEntry CycleEntry(int k) {
  record::RecordEntry e;
  e.mutable_cycle()->set_cycle(k);
  e.mutable_cycle()->set_tick(100 * k);
  e.mutable_cycle()->add_distance_m(1.5 * k);
  return e;
}

// The framing the first release wrote by hand.
std::string OldFraming(const std::vector<record::RecordEntry>& entries) {
  std::string bytes;
  google::protobuf::io::StringOutputStream raw(&bytes);
  {
    google::protobuf::io::CodedOutputStream out(&raw);
    for (const record::RecordEntry& e : entries) {
      out.WriteVarint32(static_cast<uint32_t>(e.ByteSizeLong()));
      e.SerializeWithCachedSizes(&out);
    }
  }
  return bytes;
}

TEST(RecordIoTest, WritesTheOldBytesAndReadsOldRecords) {
  testing::ScratchDir dir("record");
  const std::vector<record::RecordEntry> entries = {Header(), CycleEntry(1), CycleEntry(2)};
  const std::string path = dir.path() + "/run.pb";
  {
    RecordWriter writer(path);
    for (const auto& e : entries) writer.Write(e);
    // Each entry is in the file as soon as it is written.
    EXPECT_EQ(testing::ReadFile(path), OldFraming(entries));
  }
  const std::string old_path = dir.path() + "/old.pb";
  testing::WriteFile(old_path, OldFraming(entries));
  std::vector<int> cycles;
  RecordReadStats stats;
  EXPECT_TRUE(ReadRecord(
      old_path,
      [&](const record::RecordEntry& e) {
        if (e.has_cycle()) cycles.push_back(e.cycle().cycle());
      },
      &stats));
  EXPECT_EQ(cycles, (std::vector<int>{1, 2}));
  EXPECT_EQ(stats.entries, 3);
  EXPECT_EQ(stats.bytes_read, static_cast<int64_t>(OldFraming(entries).size()));
  EXPECT_EQ(stats.bytes_skipped, 0);
}

TEST(RecordIoTest, ATruncatedTailIsSkippedAndCounted) {
  testing::ScratchDir dir("record");
  const std::string whole = OldFraming({Header(), CycleEntry(1)});
  const std::string last = OldFraming({CycleEntry(2)});
  const std::string path = dir.path() + "/run.pb";
  // Cut the last entry at every byte: the whole ones read, the rest is skipped and counted.
  for (size_t cut = 1; cut < last.size(); ++cut) {
    testing::WriteFile(path, whole + last.substr(0, cut));
    RecordReadStats stats;
    int read = 0;
    EXPECT_FALSE(ReadRecord(
        path, [&](const record::RecordEntry&) { ++read; }, &stats))
        << cut;
    EXPECT_EQ(read, 2) << cut;
    EXPECT_EQ(stats.bytes_read, static_cast<int64_t>(whole.size()));
    EXPECT_EQ(stats.bytes_skipped, static_cast<int64_t>(cut)) << cut;
  }
}

TEST(RecordIoTest, AFileThatIsNotARecordThrows) {
  testing::ScratchDir dir("record");
  const std::string path = dir.path() + "/x.pb";
  testing::WriteFile(path, OldFraming({CycleEntry(1)}));  // no header first
  EXPECT_THROW(ReadRecord(path, [](const record::RecordEntry&) {}), std::runtime_error);
  testing::WriteFile(path, "\xff\xff\xff\xff\xff\xff garbage");
  EXPECT_THROW(ReadRecord(path, [](const record::RecordEntry&) {}), std::runtime_error);
  EXPECT_THROW(ReadRecord(dir.path() + "/missing.pb", [](const record::RecordEntry&) {}),
               std::runtime_error);
  // An empty file is a record with nothing in it yet.
  testing::WriteFile(path, "");
  EXPECT_TRUE(ReadRecord(path, [](const record::RecordEntry&) {}));
}

}  // namespace
}  // namespace bioforage
