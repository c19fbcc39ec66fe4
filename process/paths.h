// Where an executable finds its data, the same in the build tree and once installed.
#ifndef BIOFORAGE_PROCESS_PATHS_H_
#define BIOFORAGE_PROCESS_PATHS_H_

#include <string>

namespace bioforage {

// The folder of the running executable (from /proc/self/exe).
std::string ExecutableDir();

// The data folder (arenas/, campaigns/, default.textproto, cyclonedds.xml, idl/, scripts/):
// $BIOFORAGE_DATA_DIR if set, else share/bioforage beside the executable's bin/ (the build tree
// mirrors the installed layout, see the top CMakeLists.txt).
std::string DataDir();

// Creates the output folder `dir` and its parents (nothing if they exist); throws UsageError
// "FLAG DIR: cannot create FOLDER: errno text" (exit 2) if it cannot, or if `dir` is empty.
void CreateOutputDir(const std::string& dir, const std::string& flag);

// The Python interpreter for plots found at configure time (-DBIOFORAGE_PYTHON=...).
std::string DefaultPython();

}  // namespace bioforage

#endif  // BIOFORAGE_PROCESS_PATHS_H_
