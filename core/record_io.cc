#include "core/record_io.h"

#include <fcntl.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace bioforage {

using google::protobuf::util::ParseDelimitedFromZeroCopyStream;
using google::protobuf::util::SerializeDelimitedToZeroCopyStream;

RecordWriter::RecordWriter(const std::string& path, Mode mode) : path_(path) {
  const int flags =
      O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (mode == Mode::kCreate ? O_TRUNC : 0);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(
        std::string(mode == Mode::kCreate ? "cannot create record " : "cannot append to record ") +
        path + ": " + std::strerror(errno));
  }
}

RecordWriter::~RecordWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RecordWriter::Write(const record::RecordEntry& entry) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream out(&bytes);
    if (!SerializeDelimitedToZeroCopyStream(entry, &out)) {
      throw std::runtime_error("cannot encode a record entry for " + path_);
    }
  }
  // One write(2) per entry: a reader (or a crash) sees whole entries but the last.
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw std::runtime_error("cannot write record " + path_ + ": " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
}

bool ReadRecord(const std::string& path, const std::function<void(const record::RecordEntry&)>& f,
                RecordReadStats* stats) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot read record " + path + ": " + std::strerror(errno));
  struct stat st = {};
  const int64_t size = ::fstat(fd, &st) == 0 ? static_cast<int64_t>(st.st_size) : -1;
  google::protobuf::io::FileInputStream in(fd);
  in.SetCloseOnDelete(true);
  RecordReadStats local;
  RecordReadStats& s = stats != nullptr ? *stats : local;
  s = RecordReadStats{};
  for (;;) {
    record::RecordEntry entry;
    bool clean_eof = false;
    if (!ParseDelimitedFromZeroCopyStream(&entry, &in, &clean_eof)) {
      if (clean_eof) return true;  // the end of the file, after a whole entry
      if (in.GetErrno() != 0) {
        throw std::runtime_error("cannot read record " + path + ": " +
                                 std::strerror(in.GetErrno()));
      }
      if (s.entries == 0) throw std::runtime_error(path + " is not a bioforage record");
      s.bytes_skipped = size >= 0 ? size - s.bytes_read : 0;
      return false;  // truncated tail
    }
    if (s.entries == 0 && !entry.has_header()) {
      throw std::runtime_error(path + " is not a bioforage record (no header first)");
    }
    ++s.entries;
    s.bytes_read = in.ByteCount();
    f(entry);
  }
}

}  // namespace bioforage
