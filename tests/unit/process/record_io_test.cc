// The record framing (core/record_io.h): "BFR2", size, CRC-32, entry; records of the first
// release (a varint size, then the entry) still read; a truncated tail or a corrupt stretch is
// skipped and counted, the entries around it read; another version or no header throws.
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

std::string Frames(const std::vector<record::RecordEntry>& entries) {
  std::string bytes;
  for (const auto& e : entries) bytes += FrameEntry(e);
  return bytes;
}

TEST(RecordIoTest, Crc32IsZlibs) {
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(Crc32("", 0), 0u);
}

TEST(RecordIoTest, WritesFramesAndReadsOldRecords) {
  testing::ScratchDir dir("record");
  const std::vector<record::RecordEntry> entries = {Header(), CycleEntry(1), CycleEntry(2)};
  const std::string path = dir.path() + "/run.pb";
  {
    RecordWriter writer(path);
    for (const auto& e : entries) writer.Write(e);
    // Each entry is in the file as soon as it is written.
    EXPECT_EQ(testing::ReadFile(path), Frames(entries));
  }
  {
    RecordWriter more(path, RecordWriter::Mode::kAppend);  // a second writer appends
    more.Write(CycleEntry(3));
  }
  for (const std::string& bytes : {testing::ReadFile(path), OldFraming(entries)}) {
    const std::string p = dir.path() + "/x.pb";
    testing::WriteFile(p, bytes);
    std::vector<int> cycles;
    RecordReadStats stats;
    EXPECT_TRUE(ReadRecord(
        p,
        [&](const record::RecordEntry& e) {
          if (e.has_cycle()) cycles.push_back(e.cycle().cycle());
        },
        &stats));
    EXPECT_GE(cycles.size(), 2u);
    EXPECT_EQ(stats.bytes_read, static_cast<int64_t>(bytes.size()));
    EXPECT_EQ(stats.bytes_skipped, 0);
  }
}

TEST(RecordIoTest, ATruncatedTailIsSkippedAndCounted) {
  testing::ScratchDir dir("record");
  for (bool old : {false, true}) {
    const std::string whole =
        old ? OldFraming({Header(), CycleEntry(1)}) : Frames({Header(), CycleEntry(1)});
    const std::string last = old ? OldFraming({CycleEntry(2)}) : Frames({CycleEntry(2)});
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
      EXPECT_NE(stats.why.find("truncated"), std::string::npos) << stats.why;
    }
  }
}

TEST(RecordIoTest, ACorruptEntryIsSkippedAndTheRestRead) {
  testing::ScratchDir dir("record");
  const std::string head = Frames({Header(), CycleEntry(1)});
  std::string bad = Frames({CycleEntry(2)});
  const std::string tail = Frames({CycleEntry(3), CycleEntry(4)});
  bad[bad.size() - 1] ^= 0x55;  // the checksum no longer matches
  const std::string path = dir.path() + "/run.pb";
  for (const std::string& middle : {bad, std::string("random bytes, not a frame")}) {
    testing::WriteFile(path, head + middle + tail);
    std::vector<int> cycles;
    RecordReadStats stats;
    EXPECT_FALSE(ReadRecord(
        path,
        [&](const record::RecordEntry& e) {
          if (e.has_cycle()) cycles.push_back(e.cycle().cycle());
        },
        &stats));
    EXPECT_EQ(cycles, (std::vector<int>{1, 3, 4}));
    EXPECT_EQ(stats.bytes_skipped, static_cast<int64_t>(middle.size()));
    EXPECT_EQ(stats.corrupt_frames, 1);
    EXPECT_NE(stats.why.find("corrupt"), std::string::npos) << stats.why;
  }
}

TEST(RecordIoTest, AFileThatIsNotARecordThrows) {
  testing::ScratchDir dir("record");
  const std::string path = dir.path() + "/x.pb";
  testing::WriteFile(path, OldFraming({CycleEntry(1)}));  // no header first
  EXPECT_THROW(ReadRecord(path, [](const record::RecordEntry&) {}), std::runtime_error);
  testing::WriteFile(path, "\xff\xff\xff\xff\xff\xff garbage");
  EXPECT_THROW(ReadRecord(path, [](const record::RecordEntry&) {}), std::runtime_error);
  testing::WriteFile(path, Frames({CycleEntry(1)}));  // framed, but no header first
  EXPECT_THROW(ReadRecord(path, [](const record::RecordEntry&) {}), std::runtime_error);
  std::string v9 = Frames({Header()});
  v9[3] = '9';  // a format version this build does not know
  testing::WriteFile(path, v9);
  try {
    ReadRecord(path, [](const record::RecordEntry&) {});
    ADD_FAILURE() << "read a version 9 record";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("version '9'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadRecord(dir.path() + "/missing.pb", [](const record::RecordEntry&) {}),
               std::runtime_error);
  // An empty file is a record with nothing in it yet.
  testing::WriteFile(path, "");
  EXPECT_TRUE(ReadRecord(path, [](const record::RecordEntry&) {}));
}

}  // namespace
}  // namespace bioforage
