// Writing a whole file so that a reader sees either the old content or the new, never half:
// the text goes to a temporary file in the same folder, is fsynced, then renamed over the path.
#ifndef BIOFORAGE_CORE_UTIL_ATOMIC_FILE_H_
#define BIOFORAGE_CORE_UTIL_ATOMIC_FILE_H_

#include <string>

namespace bioforage {

// Replaces `path` with `text` atomically (the folder must exist). Throws std::runtime_error
// naming the path and the reason; the temporary file is removed on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_ATOMIC_FILE_H_
