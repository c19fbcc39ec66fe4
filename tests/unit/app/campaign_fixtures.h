// Synthetic arenas and run records for the campaign tests (tests/unit/app/campaign_test.cc and
// tests/integration/campaign_runner_test.cc).
#ifndef BIOFORAGE_TESTS_UNIT_APP_CAMPAIGN_FIXTURES_H_
#define BIOFORAGE_TESTS_UNIT_APP_CAMPAIGN_FIXTURES_H_

#include <filesystem>
#include <string>

#include "core/config.h"
#include "core/record_io.h"
#include "tests/util/test_util.h"

namespace bioforage::campaign::fixtures {

// An arena config named `name` (the default experiment's A1 layout) in `dir`.
inline void WriteArena(const std::string& dir, const std::string& file, const std::string& name,
                       const std::string& arena_class = "asymmetric", bool with_starts = false) {
  config::Experiment e = DefaultExperiment();
  e.mutable_arena()->set_name(name);
  e.mutable_arena()->set_arena_class(arena_class);
  if (with_starts) {
    for (int i = 0; i < 4; ++i) {
      auto* s = e.add_start();
      s->set_id(i);
      s->mutable_position()->set_x(-0.9 + 0.6 * i);
      s->mutable_position()->set_y(0.0);
    }
  }
  std::filesystem::create_directories(dir);
  testing::WriteFile((std::filesystem::path(dir) / file).string(), ExperimentToText(e));
}

// A synthetic record of `run` with `cycles` Rw cycles; `end` adds the End entry.
inline void WriteRecord(const std::string& path, const config::Experiment& config, int cycles,
                        bool end, int cycles_completed = -1,
                        const std::string& reason = "cycles done") {
  RecordWriter w(path);
  record::RecordEntry e;
  e.mutable_header()->set_format("bioforage-record/1");
  *e.mutable_header()->mutable_config() = config;
  e.mutable_header()->set_domain(7);
  w.Write(e);
  for (int k = 1; k <= cycles; ++k) {
    record::RecordEntry c;
    c.mutable_cycle()->set_cycle(k);
    c.mutable_cycle()->set_rw_time_s(50.0 + k);
    c.mutable_cycle()->set_space(2.0);
    for (int p = 0; p < 4; ++p) c.mutable_cycle()->add_retriever(p % config.robots());
    w.Write(c);
  }
  if (end) {
    record::RecordEntry x;
    x.mutable_end()->set_cycles_completed(cycles_completed >= 0 ? cycles_completed : cycles);
    x.mutable_end()->set_reason(reason);
    x.mutable_end()->set_wall_time_s(1.5);
    w.Write(x);
  }
}

}  // namespace bioforage::campaign::fixtures

#endif  // BIOFORAGE_TESTS_UNIT_APP_CAMPAIGN_FIXTURES_H_
