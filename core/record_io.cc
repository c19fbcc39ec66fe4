#include "core/record_io.h"

#include <fcntl.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "core/util/atomic_file.h"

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

// CRC-32 arithmetic modulo its polynomial (reflected, as zlib's crc32_combine): a * b.
uint32_t MultModP(uint32_t a, uint32_t b) {
  uint32_t m = 1u << 31;
  uint32_t p = 0;
  for (;;) {
    if (a & m) {
      p ^= b;
      if ((a & (m - 1)) == 0) break;
    }
    m >>= 1;
    b = (b & 1) ? (b >> 1) ^ 0xEDB88320u : b >> 1;
  }
  return p;
}

// x^(8 n) modulo the polynomial: what appending n bytes multiplies a CRC by.
uint32_t XPow8n(uint64_t n) {
  static const std::array<uint32_t, 32> kX2n = [] {  // x^(2^k)
    std::array<uint32_t, 32> t{};
    uint32_t p = 1u << 30;  // x^1
    for (uint32_t& v : t) {
      v = p;
      p = MultModP(p, p);
    }
    return t;
  }();
  uint32_t p = 1u << 31;  // x^0
  for (unsigned k = 3; n != 0; n >>= 1, ++k) {
    if (n & 1) p = MultModP(kX2n[k & 31], p);
  }
  return p;
}

uint32_t CrcUpdate(uint32_t crc, const char* data, size_t size) {
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) {
    c = kCrcTable[(c ^ static_cast<unsigned char>(data[i])) & 0xff] ^ (c >> 8);
  }
  return c ^ 0xFFFFFFFFu;
}

// The CRC-32 of any stretch of buf from `base` on in O(kStep + log size), from the CRCs of its
// prefixes every kStep bytes (one pass, buf.size() / 16 bytes of memory). Resynchronising after
// a bad frame checks every "BFR2" after it, each against a size that may reach to the end of the
// file: with this the whole read stays linear in the file's size.
class RangeCrc {
 public:
  RangeCrc(const std::string& buf, size_t base) : buf_(buf), base_(base) {
    prefix_.reserve((buf.size() - base) / kStep + 1);
    uint32_t c = 0;
    prefix_.push_back(c);
    for (size_t p = base; buf.size() - p >= kStep; p += kStep) {
      c = CrcUpdate(c, buf.data() + p, kStep);
      prefix_.push_back(c);
    }
  }
  size_t base() const { return base_; }
  // The CRC-32 of buf[begin, end), base <= begin <= end <= buf.size().
  uint32_t Of(size_t begin, size_t end) const {
    if (end - begin <= 4 * kStep) return CrcUpdate(0, buf_.data() + begin, end - begin);
    // crc(A B) = crc(A) x^(8 |B|) + crc(B), A = buf[base, begin), B = buf[begin, end).
    return Prefix(end) ^ MultModP(XPow8n(end - begin), Prefix(begin));
  }

 private:
  static constexpr size_t kStep = 64;
  uint32_t Prefix(size_t pos) const {
    const size_t i = (pos - base_) / kStep;
    const size_t at = base_ + i * kStep;
    return CrcUpdate(prefix_[i], buf_.data() + at, pos - at);
  }
  const std::string& buf_;
  size_t base_;
  std::vector<uint32_t> prefix_;  // prefix_[i]: the CRC of buf[base, base + i kStep)
};

// The entry of a whole, intact frame at `pos` and the frame's length; false if there is none.
// `crc`, if given, computes the checksum (pos >= crc->base()).
bool FrameAt(const std::string& buf, size_t pos, record::RecordEntry* entry, size_t* length,
             const RangeCrc* crc = nullptr) {
  if (buf.size() - pos < kRecordFrameHeader) return false;
  if (std::memcmp(buf.data() + pos, kRecordMagic, 4) != 0) return false;
  const uint32_t size = GetU32(buf.data() + pos + 4);
  if (size > kRecordMaxEntry || buf.size() - pos - kRecordFrameHeader < size) return false;
  const size_t begin = pos + kRecordFrameHeader;
  const char* data = buf.data() + begin;
  const uint32_t sum = crc != nullptr ? crc->Of(begin, begin + size) : Crc32(data, size);
  if (sum != GetU32(buf.data() + pos + 8)) return false;
  if (!entry->ParseFromArray(data, static_cast<int>(size))) return false;
  *length = kRecordFrameHeader + size;
  return true;
}

// The first intact frame after `pos` (buf.size() if none); each byte is looked at a bounded
// number of times whatever the sizes the frame headers claim.
size_t NextFrame(const std::string& buf, size_t pos, const RangeCrc& crc) {
  const std::string_view magic(kRecordMagic, 4);
  for (size_t p = buf.find(magic, pos + 1); p != std::string::npos; p = buf.find(magic, p + 1)) {
    record::RecordEntry e;
    size_t length = 0;
    if (FrameAt(buf, p, &e, &length, &crc)) return p;
  }
  return buf.size();
}

void CheckFirst(const std::string& path, const record::RecordEntry& entry) {
  if (!entry.has_header()) {
    throw std::runtime_error(path + " is not a bioforage record (no header first)");
  }
}

using EntryFn = std::function<void(const record::RecordEntry&)>;

// Passes a whole entry of `length` bytes to f, or skips and counts it if it has no kind this
// build knows (an entry with nothing set, or one of a newer release).
void Deliver(const record::RecordEntry& entry, size_t length, const EntryFn& f,
             RecordReadStats& s) {
  if (entry.entry_case() == record::RecordEntry::ENTRY_NOT_SET) {
    ++s.unknown_entries;
    s.bytes_skipped += static_cast<int64_t>(length);
    return;
  }
  ++s.entries;
  s.bytes_read += static_cast<int64_t>(length);
  f(entry);
}

// Why bytes were skipped, from the stats and whether the tail was cut.
std::string Why(const RecordReadStats& s, bool truncated) {
  std::string why;
  auto add = [&](const std::string& part) { why += (why.empty() ? "" : " and ") + part; };
  if (s.corrupt_frames > 0) {
    add(std::to_string(s.corrupt_frames) +
        " corrupt stretch(es) (a bad checksum or bytes that are no frame)");
  }
  if (s.unknown_entries > 0) {
    add(std::to_string(s.unknown_entries) +
        " entry(ies) of no kind this build knows (empty, or of a newer release)");
  }
  if (truncated) add("a truncated last entry (the run died while writing it)");
  return why;
}

// The first release's framing: a varint size before each entry, no checksum.
bool ReadVersion1(const std::string& path, const std::string& buf, const EntryFn& f,
                  RecordReadStats& s) {
  google::protobuf::io::ArrayInputStream in(buf.data(), static_cast<int>(buf.size()));
  for (bool first = true;; first = false) {
    record::RecordEntry entry;
    bool clean_eof = false;
    const int64_t start = in.ByteCount();
    if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&entry, &in, &clean_eof)) {
      if (clean_eof) break;
      if (first) throw std::runtime_error(path + " is not a bioforage record");
      s.bytes_skipped += static_cast<int64_t>(buf.size()) - start;
      s.why = Why(s, true);
      return false;
    }
    if (first) CheckFirst(path, entry);
    Deliver(entry, static_cast<size_t>(in.ByteCount() - start), f, s);
  }
  s.why = Why(s, false);
  return s.bytes_skipped == 0;
}

}  // namespace

uint32_t Crc32(const void* data, size_t size) {
  return CrcUpdate(0, static_cast<const char*>(data), size);
}

uint32_t Crc32Update(uint32_t crc, const void* data, size_t size) {
  return CrcUpdate(crc, static_cast<const char*>(data), size);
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
    // A short write is the disk filling up (or a file-size limit) part way: the rest says why.
    int err = n < 0 ? errno : 0;
    if (n >= 0) {
      const size_t rest = bytes.size() - static_cast<size_t>(n);
      const ssize_t more = ::write(fd_, bytes.data() + n, rest);
      if (more == static_cast<ssize_t>(rest)) return;  // whole after all
      err = more < 0 ? errno : 0;
    }
    throw WriteError(path_, err,
                     "cannot write record " + path_ + ": " +
                         (err != 0 ? std::string(std::strerror(err))
                                   : "short write, " + std::to_string(n) + " of " +
                                         std::to_string(bytes.size()) + " bytes"));
  }
}

bool ReadRecord(const std::string& path, const EntryFn& f, RecordReadStats* stats) {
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
  std::optional<RangeCrc> crc;  // built at the first bad frame: an intact record never needs it
  for (size_t pos = 0; pos < buf.size();) {
    record::RecordEntry entry;
    size_t length = 0;
    if (FrameAt(buf, pos, &entry, &length, crc ? &*crc : nullptr)) {
      if (pos == 0) CheckFirst(path, entry);
      Deliver(entry, length, f, s);
      pos += length;
      continue;
    }
    if (!crc) crc.emplace(buf, pos);
    const size_t next = NextFrame(buf, pos, *crc);
    s.bytes_skipped += static_cast<int64_t>(next - pos);
    if (next == buf.size()) {
      truncated = true;
    } else {
      ++s.corrupt_frames;
    }
    pos = next;
  }
  s.why = Why(s, truncated);
  return s.bytes_skipped == 0;
}

std::string DescribeSkipped(const std::string& path, const RecordReadStats& s) {
  return path + ": read " + std::to_string(s.entries) + " whole entries (" +
         std::to_string(s.bytes_read) + " bytes), skipped " + std::to_string(s.bytes_skipped) +
         " bytes: " + s.why;
}

}  // namespace bioforage
