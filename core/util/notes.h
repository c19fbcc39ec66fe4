// What a step has to say, for its process to log. The step classes (world/world_step,
// agent/agent_step, supervisor/supervisor_step) do no I/O: they keep their log lines here, and
// whoever drives them (a process's main, the one-process executor) takes them after each call
// and writes them (process/log.h, LogNotes). Taking notes allocates only when there is one.
#ifndef BIOFORAGE_CORE_UTIL_NOTES_H_
#define BIOFORAGE_CORE_UTIL_NOTES_H_

#include <string>
#include <utility>
#include <vector>

namespace bioforage {

struct Note {
  enum class Level { kInfo, kWarn, kError };
  Level level = Level::kInfo;
  std::string text;
};

class Notes {
 public:
  void Info(std::string text) { Add(Note::Level::kInfo, std::move(text)); }
  void Warn(std::string text) { Add(Note::Level::kWarn, std::move(text)); }
  void Error(std::string text) { Add(Note::Level::kError, std::move(text)); }
  // Every note since the last Take, oldest first.
  std::vector<Note> Take() { return std::exchange(notes_, {}); }
  bool empty() const { return notes_.empty(); }

 private:
  void Add(Note::Level level, std::string text) { notes_.push_back({level, std::move(text)}); }
  std::vector<Note> notes_;
};

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_NOTES_H_
