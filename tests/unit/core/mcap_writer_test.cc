// McapWriter (core/mcap_writer.h) against the record layouts of the MCAP specification: the bytes
// of the file read back field by field here, with no MCAP library.
#include "core/mcap_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/record_io.h"

namespace bioforage {
namespace {

// Reads little-endian fields from `bytes` at `at`, as the specification serialises them.
struct Cursor {
  const std::string& bytes;
  size_t at = 0;
  uint64_t Int(int n) {
    EXPECT_LE(at + n, bytes.size());
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= uint64_t{static_cast<unsigned char>(bytes[at + i])} << (8 * i);
    at += n;
    return v;
  }
  uint8_t U8() { return static_cast<uint8_t>(Int(1)); }
  uint16_t U16() { return static_cast<uint16_t>(Int(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Int(4)); }
  uint64_t U64() { return Int(8); }
  std::string Str() {  // uint32 length, then the bytes
    const uint32_t n = U32();
    std::string s = bytes.substr(at, n);
    at += n;
    return s;
  }
};

// One record: opcode, uint64 content length, content.
struct Record {
  uint8_t op = 0;
  size_t at = 0;  // of the opcode
  std::string content;
  size_t size() const { return 9 + content.size(); }
};

Record ReadRecordAt(const std::string& bytes, size_t at) {
  Cursor c{bytes, at};
  Record r;
  r.at = at;
  r.op = c.U8();
  const uint64_t length = c.U64();
  EXPECT_LE(c.at + length, bytes.size());
  r.content = bytes.substr(c.at, length);
  return r;
}

// The records of bytes[from, to).
std::vector<Record> Records(const std::string& bytes, size_t from, size_t to) {
  std::vector<Record> out;
  while (from < to) {
    out.push_back(ReadRecordAt(bytes, from));
    from += out.back().size();
  }
  EXPECT_EQ(from, to);
  return out;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kMagic("\x89MCAP0\r\n", 8);

class McapWriterTest : public ::testing::Test {
 protected:
  std::string path_ = ::testing::TempDir() + "/mcap_writer_test.mcap";
  void TearDown() override { std::filesystem::remove(path_); }
};

TEST_F(McapWriterTest, AnEmptyFileIsMagicHeaderDataEndSummaryFooterMagic) {
  McapWriter w(path_, {"", "test", 1024});
  w.Close();
  const std::string b = ReadAll(path_);
  ASSERT_GE(b.size(), 16u);
  EXPECT_EQ(b.substr(0, 8), kMagic);
  EXPECT_EQ(b.substr(b.size() - 8), kMagic);
  // Header: opcode 0x01, length 4 + 0 + 4 + 4, profile "", library "test".
  EXPECT_EQ(b.substr(8, 9 + 12), std::string("\x01\x0c\0\0\0\0\0\0\0\0\0\0\0\x04\0\0\0test", 21));
  const Record data_end = ReadRecordAt(b, 29);
  EXPECT_EQ(data_end.op, 0x0F);
  ASSERT_EQ(data_end.content.size(), 4u);
  EXPECT_EQ(Cursor{data_end.content}.U32(), Crc32(b.data(), 29));  // the data section's CRC
  // Footer: the last record, 20 bytes, before the magic.
  const size_t footer_at = b.size() - 8 - 29;
  const Record footer = ReadRecordAt(b, footer_at);
  ASSERT_EQ(footer.op, 0x02);
  Cursor f{footer.content};
  const uint64_t summary_start = f.U64(), summary_offset_start = f.U64();
  const uint32_t summary_crc = f.U32();
  EXPECT_EQ(summary_start, 29u + data_end.size());
  EXPECT_EQ(summary_crc, Crc32(b.data() + summary_start, footer_at + 1 + 8 + 16 - summary_start));
  // The summary: the Statistics alone (no schema, channel or chunk), then its Summary Offset.
  const std::vector<Record> summary = Records(b, summary_start, summary_offset_start);
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0].op, 0x0B);
  Cursor s{summary[0].content};
  EXPECT_EQ(s.U64(), 0u);  // messages
  EXPECT_EQ(s.U16(), 0u);  // schemas
  EXPECT_EQ(s.U32(), 0u);  // channels
  s.U32(), s.U32();        // attachments, metadata
  EXPECT_EQ(s.U32(), 0u);  // chunks
  EXPECT_EQ(s.U64(), 0u);
  EXPECT_EQ(s.U64(), 0u);
  EXPECT_EQ(s.Str(), "");  // per channel counts
  const std::vector<Record> offsets = Records(b, summary_offset_start, footer_at);
  ASSERT_EQ(offsets.size(), 1u);
  Cursor o{offsets[0].content};
  EXPECT_EQ(offsets[0].op, 0x0E);
  EXPECT_EQ(o.U8(), 0x0B);
  EXPECT_EQ(o.U64(), summary_start);
  EXPECT_EQ(o.U64(), summary[0].size());
}

// A file of one schema, two channels and four messages in three chunks (64-byte chunks: the
// first two messages fill one each, the last two share the third, out of time order), parsed.
class ChunkedFileTest : public McapWriterTest {
 protected:
  void SetUp() override {
    McapWriter w(path_, {"", "test", 64});
    const uint16_t schema = w.AddSchema("foxglove.Log", "jsonschema", "{}");
    const uint16_t a = w.AddChannel(schema, "/a", "json", {{"k", "v"}});
    const uint16_t b = w.AddChannel(schema, "/b", "json");
    EXPECT_EQ(schema, 1);
    EXPECT_EQ(a, 0);
    EXPECT_EQ(b, 1);
    w.Write(a, 5'000, payload_);
    w.Write(b, 3'000, payload_);
    w.Write(a, 4'000, "{\"n\":1}");
    w.Write(a, 2'000, "{\"n\":2}");
    w.Close();
    EXPECT_EQ(w.messages(), 4u);
    EXPECT_EQ(w.chunks(), 3u);
    b_ = ReadAll(path_);
    footer_at_ = b_.size() - 8 - 29;
    Cursor f{ReadRecordAt(b_, footer_at_).content};
    summary_start_ = f.U64();
    summary_offset_start_ = f.U64();
    data_ = Records(b_, 8, summary_start_);
    summary_ = Records(b_, summary_start_, summary_offset_start_);
  }
  const std::string payload_ = std::string(70, 'x');
  std::string b_;
  size_t footer_at_ = 0;
  uint64_t summary_start_ = 0, summary_offset_start_ = 0;
  std::vector<Record> data_, summary_;
};

// Header, chunk 1 (schema, 2 channels, a message) and its one message index, chunk 2 and its
// index, chunk 3 (two messages on /a) and its index, Data End (the CRC of every byte before it).
TEST_F(ChunkedFileTest, TheDataSectionIsChunksEachFollowedByItsMessageIndexes) {
  const std::vector<Record>& data = data_;
  std::vector<int> ops;
  for (const Record& r : data) ops.push_back(r.op);
  EXPECT_EQ(ops, (std::vector<int>{0x01, 0x06, 0x07, 0x06, 0x07, 0x06, 0x07, 0x0F}));
  // Chunk 1: start, end, uncompressed size, CRC, compression "", records.
  Cursor c{data[1].content};
  EXPECT_EQ(c.U64(), 5'000u);
  EXPECT_EQ(c.U64(), 5'000u);
  const uint64_t size = c.U64();
  const uint32_t crc = c.U32();
  EXPECT_EQ(c.Str(), "");
  EXPECT_EQ(c.U64(), size);
  const std::string records = data[1].content.substr(c.at);
  EXPECT_EQ(records.size(), size);
  EXPECT_EQ(crc, Crc32(records.data(), records.size()));
  const std::vector<Record> inner = Records(records, 0, records.size());
  ASSERT_EQ(inner.size(), 4u);
  Cursor sc{inner[0].content};  // Schema: id, name, encoding, data
  EXPECT_EQ(inner[0].op, 0x03);
  EXPECT_EQ(sc.U16(), 1);
  EXPECT_EQ(sc.Str(), "foxglove.Log");
  EXPECT_EQ(sc.Str(), "jsonschema");
  EXPECT_EQ(sc.Str(), "{}");
  Cursor ch{inner[1].content};  // Channel: id, schema id, topic, encoding, metadata
  EXPECT_EQ(inner[1].op, 0x04);
  EXPECT_EQ(ch.U16(), 0);
  EXPECT_EQ(ch.U16(), 1);
  EXPECT_EQ(ch.Str(), "/a");
  EXPECT_EQ(ch.Str(), "json");
  EXPECT_EQ(ch.Str(), std::string("\x01\0\0\0k\x01\0\0\0v", 10));
  Cursor m{inner[3].content};  // Message: channel, sequence, log time, publish time, data
  EXPECT_EQ(inner[3].op, 0x05);
  EXPECT_EQ(m.U16(), 0);
  EXPECT_EQ(m.U32(), 0u);
  EXPECT_EQ(m.U64(), 5'000u);
  EXPECT_EQ(m.U64(), 5'000u);
  EXPECT_EQ(inner[3].content.substr(m.at), payload_);

  // Data End: the CRC of every byte before it.
  EXPECT_EQ(Cursor{data[7].content}.U32(), Crc32(b_.data(), data[7].at));
}

TEST_F(ChunkedFileTest, AMessageIndexListsItsChunksMessagesInTimeOrder) {
  const std::vector<Record>& data = data_;
  // Chunk 3's message index: channel 0, its entries by log time, offsets into the records.
  Cursor c3{data[5].content};
  EXPECT_EQ(c3.U64(), 2'000u);
  EXPECT_EQ(c3.U64(), 4'000u);
  Cursor mi{data[6].content};
  EXPECT_EQ(mi.U16(), 0);
  EXPECT_EQ(mi.U32(), 32u);  // two (timestamp, offset) pairs
  EXPECT_EQ(mi.U64(), 2'000u);
  const uint64_t second = mi.U64();
  EXPECT_EQ(mi.U64(), 4'000u);
  EXPECT_EQ(mi.U64(), 0u);
  Cursor c3r{data[5].content};
  c3r.at = 8 + 8 + 8 + 4 + 4 + 8;
  const std::string records3 = data[5].content.substr(c3r.at);
  Cursor second_message{records3, static_cast<size_t>(second)};
  EXPECT_EQ(second_message.U8(), 0x05);
  second_message.U64();
  second_message.U16();
  EXPECT_EQ(second_message.U32(), 2u);  // /a's third message
  EXPECT_EQ(second_message.U64(), 2'000u);
}

TEST_F(ChunkedFileTest, TheSummaryHoldsSchemasChannelsStatisticsAndChunkIndexes) {
  const std::vector<Record>& data = data_;
  const std::vector<Record>& summary = summary_;
  std::vector<int> ops;
  Cursor chunk{data[1].content};
  chunk.at = 16;
  const uint64_t size = chunk.U64();
  const std::vector<Record> inner = Records(data[1].content, 40, data[1].content.size());
  // Summary: schemas, channels, statistics, chunk indexes, each group named by an offset.
  ops.clear();
  for (const Record& r : summary) ops.push_back(r.op);
  EXPECT_EQ(ops, (std::vector<int>{0x03, 0x04, 0x04, 0x0B, 0x08, 0x08, 0x08}));
  EXPECT_EQ(summary[0].content, inner[0].content);
  EXPECT_EQ(summary[1].content, inner[1].content);
  Cursor st{summary[3].content};
  EXPECT_EQ(st.U64(), 4u);
  EXPECT_EQ(st.U16(), 1u);
  EXPECT_EQ(st.U32(), 2u);
  st.U32(), st.U32();
  EXPECT_EQ(st.U32(), 3u);
  EXPECT_EQ(st.U64(), 2'000u);
  EXPECT_EQ(st.U64(), 5'000u);
  EXPECT_EQ(st.Str(), std::string("\0\0\x03\0\0\0\0\0\0\0\x01\0\x01\0\0\0\0\0\0\0", 20));
  // Chunk index 1: times, the chunk's offset and length, its message index offsets and length,
  // compression, sizes.
  Cursor ci{summary[4].content};
  EXPECT_EQ(ci.U64(), 5'000u);
  EXPECT_EQ(ci.U64(), 5'000u);
  EXPECT_EQ(ci.U64(), data[1].at);
  EXPECT_EQ(ci.U64(), data[1].size());
  Cursor map{ci.Str()};
  ASSERT_EQ(map.bytes.size(), 10u);
  EXPECT_EQ(map.U16(), 0);
  EXPECT_EQ(map.U64(), data[2].at);
  EXPECT_EQ(ci.U64(), data[2].size());
  EXPECT_EQ(ci.Str(), "");
  EXPECT_EQ(ci.U64(), size);
  EXPECT_EQ(ci.U64(), size);
  const std::vector<Record> offsets = Records(b_, summary_offset_start_, footer_at_);
  ASSERT_EQ(offsets.size(), 4u);
  const std::vector<std::pair<int, size_t>> groups = {{0x03, 0}, {0x04, 1}, {0x0B, 3}, {0x08, 4}};
  for (size_t g = 0; g < groups.size(); ++g) {
    Cursor o{offsets[g].content};
    EXPECT_EQ(o.U8(), groups[g].first);
    EXPECT_EQ(o.U64(), summary[groups[g].second].at);
  }
}

TEST_F(McapWriterTest, AWriterThatNeverClosedLeavesNoFooter) {
  {
    McapWriter w(path_, {"", "test", 1 << 20});
    w.AddChannel(w.AddSchema("s", "jsonschema", "{}"), "/a", "json");
    w.Write(0, 1, "{}");
  }
  const std::string b = ReadAll(path_);
  EXPECT_EQ(b.substr(0, 8), kMagic);
  EXPECT_NE(b.substr(b.size() - 8), kMagic);
}

TEST(Crc32UpdateTest, ContinuesTheCrcOfTheBytesBefore) {
  EXPECT_EQ(Crc32Update(Crc32("ab", 2), "cd", 2), Crc32("abcd", 4));
  EXPECT_EQ(Crc32Update(0, "abcd", 4), Crc32("abcd", 4));
}

TEST_F(McapWriterTest, BadIdsAndPathsThrow) {
  McapWriter w(path_, {});
  EXPECT_THROW(w.AddChannel(1, "/a", "json"), std::invalid_argument);  // no schema 1 yet
  EXPECT_THROW(w.Write(0, 0, "{}"), std::invalid_argument);
  EXPECT_THROW(McapWriter("/nonexistent/folder/x.mcap", {}), std::runtime_error);
}

}  // namespace
}  // namespace bioforage
