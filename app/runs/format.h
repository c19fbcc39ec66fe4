// Small text and file helpers of the campaign and report tools.
#ifndef BIOFORAGE_APP_RUNS_FORMAT_H_
#define BIOFORAGE_APP_RUNS_FORMAT_H_

#include <filesystem>
#include <string>

namespace bioforage::campaign {

// v with `precision` decimals ("%.*f"); "n/a" if v is not finite.
std::string Num(double v, int precision);
// s without leading and trailing white space.
std::string Trim(const std::string& s);
// True if p is a regular file (no exception).
bool IsFile(const std::filesystem::path& p);
// Seconds since the Unix epoch, wall clock.
double NowUnix();
// "1h02m", "3m05s", "42s"; "?" for a negative or non-finite value.
std::string FormatDuration(double seconds);

}  // namespace bioforage::campaign

#endif  // BIOFORAGE_APP_RUNS_FORMAT_H_
