// Seeded random edits of a config's or a spec's text, for the fuzz tests of the loaders
// (tests/unit/app/config_fuzz_test.cc, tests/integration/spec_fuzz_test.cc).
#ifndef BIOFORAGE_TESTS_UTIL_TEXT_MUTATION_H_
#define BIOFORAGE_TESTS_UTIL_TEXT_MUTATION_H_

#include <random>
#include <string>

namespace bioforage::testing {

// One to three edits of `text`: a number replaced by an extreme one (nan, inf, 1e308, 2^31, ...),
// a span deleted, random bytes (often not UTF-8) inserted, a truncation, a line duplicated, a
// crafted field added (bad values, bad faults, deep nesting), a character replaced by syntax,
// the second half appended again. The same rng state gives the same text.
std::string MutateText(std::mt19937_64& rng, std::string text);

}  // namespace bioforage::testing

#endif  // BIOFORAGE_TESTS_UTIL_TEXT_MUTATION_H_
