#include "core/record_io.h"

#include <fcntl.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace bioforage {

RecordWriter::RecordWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot create record " + path + ": " + std::strerror(errno));
  }
}

RecordWriter::~RecordWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void RecordWriter::Write(const record::RecordEntry& entry) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream out(&raw);
    out.WriteVarint32(static_cast<uint32_t>(entry.ByteSizeLong()));
    entry.SerializeWithCachedSizes(&out);
  }
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() ||
      std::fflush(file_) != 0) {
    throw std::runtime_error("cannot write record " + path_ + ": " + std::strerror(errno));
  }
}

bool ReadRecord(const std::string& path, const std::function<void(const record::RecordEntry&)>& f) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot read record " + path + ": " + std::strerror(errno));
  google::protobuf::io::FileInputStream raw(fd);
  raw.SetCloseOnDelete(true);
  google::protobuf::io::CodedInputStream in(&raw);
  in.SetTotalBytesLimit(std::numeric_limits<int>::max());
  bool first = true;
  for (;;) {
    uint32_t size = 0;
    if (!in.ReadVarint32(&size)) return true;  // the end of the file
    const auto limit = in.PushLimit(static_cast<int>(size));
    record::RecordEntry entry;
    const bool ok = entry.ParseFromCodedStream(&in) && in.BytesUntilLimit() == 0;
    in.PopLimit(limit);
    if (!ok) {
      if (first) throw std::runtime_error(path + " is not a bioforage record");
      return false;  // truncated tail
    }
    if (first && !entry.has_header()) {
      throw std::runtime_error(path + " is not a bioforage record (no header first)");
    }
    first = false;
    f(entry);
  }
}

}  // namespace bioforage
