// Writing an MCAP file (the MCAP format specification, major version 0): timestamped messages on
// channels, each channel with its schema, in uncompressed chunks, indexed:
//
//   magic | Header | Chunk, its Message Index records, ... | Data End (CRC-32 of the data section)
//   | summary: Schema records, Channel records, Statistics, Chunk Index records
//   | Summary Offset records (one per group of the summary) | Footer (CRC-32 of the summary) |
//   magic
//
// Every record is its opcode (1 byte), its content's length (uint64) and its content, integers
// little-endian, strings and byte strings after their uint32 length. A Schema and a Channel go into
// the chunk open when they are added, so a reader reading from the start meets them before their
// messages; the summary repeats them for a reader that starts at the footer. A chunk is closed
// once its records reach Options::chunk_bytes. The CRC-32 is the record's own (core/record_io.h).
// A file whose writer died before Close() has no footer: MCAP readers report it as truncated.
#ifndef BIOFORAGE_CORE_MCAP_WRITER_H_
#define BIOFORAGE_CORE_MCAP_WRITER_H_

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bioforage {

// The first and last 8 bytes of every MCAP file.
inline constexpr char kMcapMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// The record opcodes of the specification this writer uses.
enum class McapOp : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

class McapWriter {
 public:
  struct Options {
    std::string profile;  // the Header's profile: "" (none of the well-known ones)
    std::string library;  // the Header's library: who wrote the file
    size_t chunk_bytes = 1 << 20;
  };
  // Creates (truncates) `path` and writes the magic and the Header; throws std::runtime_error.
  McapWriter(const std::string& path, Options options);
  // Closes the file; without Close() it stays without its summary and footer (truncated).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // A schema (name, encoding such as "jsonschema", its text); returns its id (1, 2, ...).
  uint16_t AddSchema(const std::string& name, const std::string& encoding, std::string_view data);
  // A channel of messages of `schema_id` in `message_encoding` ("json"); returns its id.
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic,
                      const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata = {});
  // One message, log time and publish time in ns; its sequence is its number on its channel.
  void Write(uint16_t channel_id, uint64_t log_time_ns, std::string_view data);
  // Closes the last chunk and writes the Data End, the summary, the summary offsets, the Footer
  // and the magic; throws std::runtime_error if the file cannot be written.
  void Close();

  uint64_t messages() const { return message_count_; }
  uint32_t chunks() const { return static_cast<uint32_t>(chunk_indexes_.size()); }
  uint64_t bytes() const { return offset_; }

 private:
  struct Chunk {
    std::string records;
    uint64_t start = 0, end = 0;  // message log times, ns
    bool has_messages = false;
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;  // channel: time, offset
  };
  void Put(std::string_view bytes);  // to the file, counting the offset and the data CRC
  void FlushChunk();

  std::string path_;
  std::FILE* file_ = nullptr;
  Options options_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  Chunk chunk_;
  std::vector<std::string> schemas_;   // their records, for the summary
  std::vector<std::string> channels_;  // likewise
  std::vector<std::string> chunk_indexes_;
  std::map<uint16_t, uint64_t> channel_counts_;
  std::vector<uint32_t> sequence_;  // per channel id
  uint64_t message_count_ = 0;
  uint64_t start_ = 0, end_ = 0;
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_MCAP_WRITER_H_
