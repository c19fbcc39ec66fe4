// Writing a whole file so that a reader sees either the old content or the new, never half:
// the text goes to a temporary file in the same folder, is fsynced, then renamed over the path.
#ifndef BIOFORAGE_CORE_UTIL_ATOMIC_FILE_H_
#define BIOFORAGE_CORE_UTIL_ATOMIC_FILE_H_

#include <stdexcept>
#include <string>

namespace bioforage {

// A file that could not be written (a full disk, a file-size limit, a read-only folder): the
// file and the errno, for a run's truthful status (summary.json's "write_error"). what() reads
// "cannot write FILE: REASON".
class WriteError : public std::runtime_error {
 public:
  WriteError(std::string file, int error_number, const std::string& what);
  // "cannot write FILE: strerror(error_number)".
  WriteError(const std::string& file, int error_number);
  const std::string& file() const { return file_; }
  int error_number() const { return errno_; }  // 0: no errno (a short write)

 private:
  std::string file_;
  int errno_;
};

// Replaces `path` with `text` atomically (the folder must exist). Throws WriteError naming the
// path and the reason; the temporary file is removed on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_ATOMIC_FILE_H_
