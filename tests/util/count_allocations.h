// A counting allocator for a test binary: every malloc / calloc / realloc (operator new, Eigen,
// OpenCV and Cyclone allocate through them) is counted by interposing them over glibc's.
// Include this header in exactly one file of a test executable and read
// bioforage::testing::Allocations() before and after the code that must not allocate.
#ifndef BIOFORAGE_TESTS_UTIL_COUNT_ALLOCATIONS_H_
#define BIOFORAGE_TESTS_UTIL_COUNT_ALLOCATIONS_H_

#include <cstddef>

extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
}

namespace bioforage::testing {
inline long allocation_count = 0;
// Allocation calls so far in this process.
inline long Allocations() { return allocation_count; }
}  // namespace bioforage::testing

extern "C" {
void* malloc(size_t size) {
  ++bioforage::testing::allocation_count;
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  ++bioforage::testing::allocation_count;
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) {
  ++bioforage::testing::allocation_count;
  return __libc_realloc(pointer, size);
}
}

#endif  // BIOFORAGE_TESTS_UTIL_COUNT_ALLOCATIONS_H_
