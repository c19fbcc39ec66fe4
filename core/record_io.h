// Writing and reading the binary run record (core/proto/record.proto): RecordEntry messages,
// each preceded by its size as a varint (protobuf's delimited-message format, the one
// google::protobuf::util::SerializeDelimitedToZeroCopyStream writes), each flushed to the file as
// it is written.
#ifndef BIOFORAGE_RECORD_IO_H_
#define BIOFORAGE_RECORD_IO_H_

#include <cstdint>
#include <functional>
#include <string>

#include "core/proto/record.pb.h"

namespace bioforage {

class RecordWriter {
 public:
  enum class Mode { kCreate, kAppend };
  // kCreate creates (truncates) the file, kAppend appends to it (creating it if missing); throws
  // std::runtime_error if it cannot. The file is opened O_APPEND and each entry goes out in one
  // write(2), so several writers (the supervisor, the launcher's fault entries, a restarted
  // supervisor) interleave whole entries.
  explicit RecordWriter(const std::string& path, Mode mode = Mode::kCreate);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  // Appends one entry and hands it to the OS, so it survives this process dying.
  void Write(const record::RecordEntry& entry);

 private:
  std::string path_;
  int fd_ = -1;
};

// What ReadRecord read.
struct RecordReadStats {
  int64_t entries = 0;        // entries read whole (and passed to f)
  int64_t bytes_read = 0;     // the bytes of those entries, size prefixes included
  int64_t bytes_skipped = 0;  // the bytes after them: a truncated last entry (0 if complete)
};

// Calls f for each entry of a record file in order. A truncated last entry (a run that died
// while writing it) ends the read quietly and returns false; a file that is not a record throws
// std::runtime_error. Returns true if the whole file was read. `stats`, if given, says how much.
bool ReadRecord(const std::string& path, const std::function<void(const record::RecordEntry&)>& f,
                RecordReadStats* stats = nullptr);

}  // namespace bioforage

#endif  // BIOFORAGE_RECORD_IO_H_
