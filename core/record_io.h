// Writing and reading the binary run record (core/proto/record.proto): a stream of RecordEntry
// messages, each in a frame
//
//   "BFR2" (4 bytes) | size of the entry (uint32, little-endian) | CRC-32 of the entry (uint32,
//   little-endian, IEEE 802.3, zlib's crc32) | the entry (protobuf)
//
// appended in one write(2) per entry, so a record is append-only and several writers (the
// supervisor, the launcher's fault entries, a restarted supervisor) interleave whole entries.
// Records of the first release (each entry preceded by its size as a varint, no checksum) still
// read. docs/outputs.md describes the format.
#ifndef BIOFORAGE_RECORD_IO_H_
#define BIOFORAGE_RECORD_IO_H_

#include <cstdint>
#include <functional>
#include <string>

#include "core/proto/record.pb.h"

namespace bioforage {

// The frame's magic: "BFR" and the format version.
inline constexpr char kRecordMagic[4] = {'B', 'F', 'R', '2'};
inline constexpr size_t kRecordFrameHeader = 12;  // magic, size, CRC
inline constexpr uint32_t kRecordMaxEntry = 64u << 20;

// CRC-32 (IEEE, as zlib's crc32) of `size` bytes.
uint32_t Crc32(const void* data, size_t size);
// The CRC-32 of the bytes whose CRC-32 is `crc` followed by `size` more (zlib's crc32(crc, ...)):
// Crc32Update(Crc32(a), b) == Crc32(a b), Crc32Update(0, a) == Crc32(a).
uint32_t Crc32Update(uint32_t crc, const void* data, size_t size);
// One entry as it goes into the file: its frame header and its bytes.
std::string FrameEntry(const record::RecordEntry& entry);
// The same into `out` (resized; a kept string is reused without allocating once large enough).
void FrameEntry(const record::RecordEntry& entry, std::string* out);

class RecordWriter {
 public:
  enum class Mode { kCreate, kAppend };
  // kCreate creates (truncates) the file, kAppend appends to it (creating it if missing); throws
  // std::runtime_error if it cannot.
  explicit RecordWriter(const std::string& path, Mode mode = Mode::kCreate);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  // Appends one entry in one write(2), so it survives this process dying.
  void Write(const record::RecordEntry& entry);

 private:
  std::string path_;
  int fd_ = -1;
  std::string frame_;  // the last entry's frame, kept: a write allocates nothing
};

// What ReadRecord read.
struct RecordReadStats {
  int64_t entries = 0;          // entries read whole (and passed to f)
  int64_t bytes_read = 0;       // the bytes of those entries, frames included
  int64_t bytes_skipped = 0;    // the bytes not read: a truncated tail, corrupt frames, the
                                // frames of unknown entries
  int64_t corrupt_frames = 0;   // stretches of bytes skipped before a good frame (bad CRC, magic)
  int64_t unknown_entries = 0;  // intact entries of no kind this build knows (none set, newer)
  std::string why;              // why bytes were skipped ("" if none)
};

// Calls f for each whole, intact entry of a record file in order. A truncated last entry (a run
// that died while writing it), a corrupt stretch (a bad checksum, bytes that are no frame) or an
// entry of no kind this build knows (nothing set in its oneof, or a kind of a newer release) is
// skipped: the read goes on at the next intact frame, counts the bytes in `stats` and returns
// false. A file that is not a record (no header first, another format version) throws
// std::runtime_error. Returns true if the whole file was read (an empty file is: a record with
// nothing in it yet; stats->entries says so). Linear in the file's size whatever its bytes are,
// corrupt frame headers claiming sizes to the end of the file included.
bool ReadRecord(const std::string& path, const std::function<void(const record::RecordEntry&)>& f,
                RecordReadStats* stats = nullptr);

// "PATH: read N whole entries (B bytes), skipped S bytes: WHY", for a read that skipped bytes.
std::string DescribeSkipped(const std::string& path, const RecordReadStats& stats);

}  // namespace bioforage

#endif  // BIOFORAGE_RECORD_IO_H_
