#include "core/util/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace bioforage {
namespace {

// Closes the descriptor and removes the temporary file unless the rename happened.
class TempFile {
 public:
  explicit TempFile(const std::string& path) : path_(path + ".tmp-XXXXXX") {
    fd_ = mkstemp(path_.data());
    if (fd_ < 0) Fail("cannot create");
  }
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(path_.c_str());
  }
  void Write(const std::string& text) {
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) Fail("cannot write");
      done += static_cast<size_t>(n);
    }
    // mkstemp makes the file 0600; written files are as ofstream would make them.
    if (::fchmod(fd_, 0644) != 0 || ::fsync(fd_) != 0) Fail("cannot sync");
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) Fail("cannot close");
  }
  void RenameTo(const std::string& path) {
    if (std::rename(path_.c_str(), path.c_str()) != 0) {
      const int err = errno;
      throw WriteError(
          path, err, "cannot write " + path + ": rename from " + path_ + ": " + std::strerror(err));
    }
    renamed_ = true;
  }

 private:
  [[noreturn]] void Fail(const char* what) {
    const int err = errno;
    throw WriteError(path_, err, std::string(what) + " " + path_ + ": " + std::strerror(err));
  }
  std::string path_;
  int fd_ = -1;
  bool renamed_ = false;
};

}  // namespace

WriteError::WriteError(std::string file, int error_number, const std::string& what)
    : std::runtime_error(what), file_(std::move(file)), errno_(error_number) {}

WriteError::WriteError(const std::string& file, int error_number)
    : WriteError(file, error_number, "cannot write " + file + ": " + std::strerror(error_number)) {}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  TempFile tmp(path);
  tmp.Write(text);
  tmp.RenameTo(path);
  // The rename itself survives a crash once the folder is synced (best effort).
  const std::string parent = std::filesystem::path(path).parent_path().string();
  const std::string dir = parent.empty() ? std::string(".") : parent;
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace bioforage
