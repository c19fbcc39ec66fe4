#include "core/mcap_writer.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/record_io.h"

namespace bioforage {
namespace {

// The content of one record, field by field, as the specification serialises them.
class Fields {
 public:
  Fields& U8(uint8_t v) { return Int(v, 1); }
  Fields& U16(uint16_t v) { return Int(v, 2); }
  Fields& U32(uint32_t v) { return Int(v, 4); }
  Fields& U64(uint64_t v) { return Int(v, 8); }
  // String, and Bytes with a uint32 length: the length, then the bytes.
  Fields& Str(std::string_view s) {
    U32(static_cast<uint32_t>(s.size()));
    bytes_.append(s);
    return *this;
  }
  Fields& Raw(std::string_view s) {
    bytes_.append(s);
    return *this;
  }
  // Map<string, string>: its byte length, then each key and value as a String.
  Fields& StrMap(const std::map<std::string, std::string>& m) {
    Fields entries;
    for (const auto& [k, v] : m) entries.Str(k).Str(v);
    return Str(entries.bytes());
  }
  // Map<uint16, uint64>, likewise.
  Fields& CountMap(const std::map<uint16_t, uint64_t>& m) {
    Fields entries;
    for (const auto& [k, v] : m) entries.U16(k).U64(v);
    return Str(entries.bytes());
  }
  const std::string& bytes() const { return bytes_; }

 private:
  Fields& Int(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    return *this;
  }
  std::string bytes_;
};

// opcode | content length (uint64) | content.
std::string Record(McapOp op, const Fields& content) {
  Fields r;
  r.U8(static_cast<uint8_t>(op)).U64(content.bytes().size()).Raw(content.bytes());
  return r.bytes();
}

}  // namespace

McapWriter::McapWriter(const std::string& path, Options options)
    : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  Put(std::string_view(kMcapMagic, sizeof kMcapMagic));
  Put(Record(McapOp::kHeader, Fields().Str(options_.profile).Str(options_.library)));
}

McapWriter::~McapWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void McapWriter::Put(std::string_view bytes) {
  if (file_ == nullptr) throw std::runtime_error("cannot write " + path_ + ": it is closed");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  }
  offset_ += bytes.size();
  data_crc_ = Crc32Update(data_crc_, bytes.data(), bytes.size());
}

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                               std::string_view data) {
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schemas_.push_back(Record(McapOp::kSchema, Fields().U16(id).Str(name).Str(encoding).Str(data)));
  chunk_.records += schemas_.back();
  return id;
}

uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic,
                                const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) throw std::invalid_argument("McapWriter: unknown schema id");
  const auto id = static_cast<uint16_t>(channels_.size());
  channels_.push_back(
      Record(McapOp::kChannel,
             Fields().U16(id).U16(schema_id).Str(topic).Str(message_encoding).StrMap(metadata)));
  chunk_.records += channels_.back();
  sequence_.push_back(0);
  return id;
}

void McapWriter::Write(uint16_t channel_id, uint64_t log_time_ns, std::string_view data) {
  if (channel_id >= channels_.size()) throw std::invalid_argument("McapWriter: unknown channel");
  chunk_.index[channel_id].emplace_back(log_time_ns, chunk_.records.size());
  chunk_.records += Record(McapOp::kMessage, Fields()
                                                 .U16(channel_id)
                                                 .U32(sequence_[channel_id]++)
                                                 .U64(log_time_ns)
                                                 .U64(log_time_ns)  // publish time
                                                 .Raw(data));
  chunk_.start = chunk_.has_messages ? std::min(chunk_.start, log_time_ns) : log_time_ns;
  chunk_.end = chunk_.has_messages ? std::max(chunk_.end, log_time_ns) : log_time_ns;
  start_ = message_count_ > 0 ? std::min(start_, log_time_ns) : log_time_ns;
  end_ = message_count_ > 0 ? std::max(end_, log_time_ns) : log_time_ns;
  chunk_.has_messages = true;
  ++channel_counts_[channel_id];
  ++message_count_;
  if (chunk_.records.size() >= options_.chunk_bytes) FlushChunk();
}

// The chunk (uncompressed), then one Message Index per channel in it, its entries in log time
// order; its Chunk Index is kept for the summary.
void McapWriter::FlushChunk() {
  if (chunk_.records.empty()) return;
  const uint64_t chunk_start = offset_;
  const std::string& records = chunk_.records;
  Put(Record(McapOp::kChunk, Fields()
                                 .U64(chunk_.start)
                                 .U64(chunk_.end)
                                 .U64(records.size())
                                 .U32(Crc32(records.data(), records.size()))
                                 .Str("")  // no compression
                                 .U64(records.size())
                                 .Raw(records)));
  const uint64_t chunk_length = offset_ - chunk_start;
  std::map<uint16_t, uint64_t> index_offsets;
  for (auto& [channel, entries] : chunk_.index) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Fields array;
    for (const auto& [time, at] : entries) array.U64(time).U64(at);
    index_offsets[channel] = offset_;
    Put(Record(McapOp::kMessageIndex, Fields().U16(channel).Str(array.bytes())));
  }
  chunk_indexes_.push_back(
      Record(McapOp::kChunkIndex, Fields()
                                      .U64(chunk_.start)
                                      .U64(chunk_.end)
                                      .U64(chunk_start)
                                      .U64(chunk_length)
                                      .CountMap(index_offsets)
                                      .U64(offset_ - chunk_start - chunk_length)
                                      .Str("")
                                      .U64(records.size())
                                      .U64(records.size())));
  chunk_ = Chunk();
}

void McapWriter::Close() {
  if (file_ == nullptr) return;
  FlushChunk();
  Put(Record(McapOp::kDataEnd, Fields().U32(data_crc_)));
  const uint64_t summary_start = offset_;
  data_crc_ = 0;  // from here: the summary's CRC
  std::vector<std::string> statistics = {Record(McapOp::kStatistics,
                                                Fields()
                                                    .U64(message_count_)
                                                    .U16(static_cast<uint16_t>(schemas_.size()))
                                                    .U32(static_cast<uint32_t>(channels_.size()))
                                                    .U32(0)  // attachments
                                                    .U32(0)  // metadata
                                                    .U32(chunks())
                                                    .U64(start_)
                                                    .U64(end_)
                                                    .CountMap(channel_counts_))};
  Fields offsets;
  for (const auto& [op, group] :
       {std::pair{McapOp::kSchema, &schemas_}, std::pair{McapOp::kChannel, &channels_},
        std::pair{McapOp::kStatistics, &statistics},
        std::pair{McapOp::kChunkIndex, &chunk_indexes_}}) {
    if (group->empty()) continue;
    const uint64_t group_start = offset_;
    for (const std::string& r : *group) Put(r);
    offsets.Raw(
        Record(McapOp::kSummaryOffset,
               Fields().U8(static_cast<uint8_t>(op)).U64(group_start).U64(offset_ - group_start)));
  }
  const uint64_t summary_offset_start = offset_;
  Put(offsets.bytes());
  // The footer's CRC covers the summary up to and with its own summary_offset_start field.
  Fields footer_head;
  footer_head.U8(static_cast<uint8_t>(McapOp::kFooter))
      .U64(20)
      .U64(summary_start)
      .U64(summary_offset_start);
  Put(footer_head.bytes());
  Put(Fields().U32(data_crc_).bytes());
  Put(std::string_view(kMcapMagic, sizeof kMcapMagic));
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) {
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  }
}

}  // namespace bioforage
