#include "core/record_io.h"

#include <fcntl.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace bioforage {
namespace {

constexpr std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<uint32_t, 256> kCrcTable = MakeCrcTable();

void PutU32(uint32_t v, char* out) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
uint32_t GetU32(const char* in) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<unsigned char>(in[i])) << (8 * i);
  return v;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read record " + path + ": " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The entry of a whole, intact frame at `pos` and the frame's length; false if there is none.
bool FrameAt(const std::string& buf, size_t pos, record::RecordEntry* entry, size_t* length) {
  if (buf.size() - pos < kRecordFrameHeader) return false;
  if (std::memcmp(buf.data() + pos, kRecordMagic, 4) != 0) return false;
  const uint32_t size = GetU32(buf.data() + pos + 4);
  if (size > kRecordMaxEntry || buf.size() - pos - kRecordFrameHeader < size) return false;
  const char* data = buf.data() + pos + kRecordFrameHeader;
  if (Crc32(data, size) != GetU32(buf.data() + pos + 8)) return false;
  if (!entry->ParseFromArray(data, static_cast<int>(size))) return false;
  *length = kRecordFrameHeader + size;
  return true;
}

// The first intact frame after `pos` (buf.size() if none).
size_t NextFrame(const std::string& buf, size_t pos) {
  const std::string_view magic(kRecordMagic, 4);
  for (size_t p = buf.find(magic, pos + 1); p != std::string::npos; p = buf.find(magic, p + 1)) {
    record::RecordEntry e;
    size_t length = 0;
    if (FrameAt(buf, p, &e, &length)) return p;
  }
  return buf.size();
}

void CheckFirst(const std::string& path, const record::RecordEntry& entry) {
  if (!entry.has_header()) {
    throw std::runtime_error(path + " is not a bioforage record (no header first)");
  }
}

// The first release's framing: a varint size before each entry, no checksum.
bool ReadVersion1(const std::string& path, const std::string& buf,
                  const std::function<void(const record::RecordEntry&)>& f, RecordReadStats& s) {
  google::protobuf::io::ArrayInputStream in(buf.data(), static_cast<int>(buf.size()));
  for (;;) {
    record::RecordEntry entry;
    bool clean_eof = false;
    if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&entry, &in, &clean_eof)) {
      if (clean_eof) return true;
      if (s.entries == 0) throw std::runtime_error(path + " is not a bioforage record");
      s.bytes_skipped = static_cast<int64_t>(buf.size()) - s.bytes_read;
      s.why = "a truncated last entry (the run died while writing it)";
      return false;
    }
    if (s.entries == 0) CheckFirst(path, entry);
    ++s.entries;
    s.bytes_read = in.ByteCount();
    f(entry);
  }
}

}  // namespace

uint32_t Crc32(const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ p[i]) & 0xff] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string FrameEntry(const record::RecordEntry& entry) {
  std::string frame;
  FrameEntry(entry, &frame);
  return frame;
}

void FrameEntry(const record::RecordEntry& entry, std::string* out) {
  const size_t size = entry.ByteSizeLong();
  out->resize(kRecordFrameHeader + size);
  char* payload = out->data() + kRecordFrameHeader;
  if (!entry.SerializeToArray(payload, static_cast<int>(size))) {
    throw std::runtime_error("cannot encode a record entry");
  }
  std::memcpy(out->data(), kRecordMagic, 4);
  PutU32(static_cast<uint32_t>(size), out->data() + 4);
  PutU32(Crc32(payload, size), out->data() + 8);
}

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
  FrameEntry(entry, &frame_);
  const std::string& bytes = frame_;
  // One write(2) per entry (O_APPEND): a reader, or a crash, sees whole entries but the last.
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  if (n != static_cast<ssize_t>(bytes.size())) {
    throw std::runtime_error("cannot write record " + path_ + ": " +
                             (n < 0 ? std::strerror(errno) : "short write"));
  }
}

bool ReadRecord(const std::string& path, const std::function<void(const record::RecordEntry&)>& f,
                RecordReadStats* stats) {
  const std::string buf = ReadAll(path);
  RecordReadStats local;
  RecordReadStats& s = stats != nullptr ? *stats : local;
  s = RecordReadStats{};
  if (buf.empty()) return true;  // a record with nothing in it yet
  if (buf.size() >= 4 && buf.compare(0, 3, "BFR") == 0 && buf[3] != kRecordMagic[3]) {
    throw std::runtime_error(path + " is a bioforage record of format version '" +
                             std::string(1, buf[3]) + "'; this build reads versions 1 and 2");
  }
  if (buf.compare(0, 4, std::string_view(kRecordMagic, 4)) != 0) {
    return ReadVersion1(path, buf, f, s);
  }
  bool truncated = false;
  for (size_t pos = 0; pos < buf.size();) {
    record::RecordEntry entry;
    size_t length = 0;
    if (FrameAt(buf, pos, &entry, &length)) {
      if (pos == 0) CheckFirst(path, entry);
      ++s.entries;
      s.bytes_read += static_cast<int64_t>(length);
      f(entry);
      pos += length;
      continue;
    }
    const size_t next = NextFrame(buf, pos);
    s.bytes_skipped += static_cast<int64_t>(next - pos);
    if (next == buf.size()) {
      truncated = true;
    } else {
      ++s.corrupt_frames;
    }
    pos = next;
  }
  if (s.bytes_skipped == 0) return true;
  std::string why;
  if (s.corrupt_frames > 0) {
    why = std::to_string(s.corrupt_frames) + " corrupt stretch(es) (a bad checksum or bytes " +
          "that are no frame)";
  }
  if (truncated) {
    why += (why.empty() ? "" : " and ") +
           std::string("a truncated last entry (the run died while writing it)");
  }
  s.why = why;
  return false;
}

}  // namespace bioforage
