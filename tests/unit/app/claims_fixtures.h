// Synthetic campaigns for the claims' rules: runs built as measures (app/runs/measures.h),
// not records, so that each rule's input is set directly. Used by claims_rules_test.cc and
// paper_values_test.cc.
#ifndef BIOFORAGE_TESTS_UNIT_APP_CLAIMS_FIXTURES_H_
#define BIOFORAGE_TESTS_UNIT_APP_CLAIMS_FIXTURES_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/report/analyse.h"
#include "app/report/claims.h"

namespace bioforage::report::testing_claims {

// One run: by default complete, specialised (D rises), S(w) 1 in every window, Rw time 20 s.
struct SynthRun {
  RunMetrics m;
  std::string variant;

  static SynthRun Make(const std::string& arena, const std::string& cls, int robots, uint64_t seed,
                       int cycles) {
    SynthRun r;
    RunMetrics& m = r.m;
    m.arena = arena;
    m.arena_class = cls;
    m.robots = robots;
    m.sequence = "B-Y-R-V";
    m.sequence_colours = {1, 2, 3, 4};
    m.seed = seed;
    m.cycles = m.cycles_requested = cycles;
    m.complete = true;
    m.window = 10;
    m.early_window = 10;
    m.specialisation.assign(static_cast<size_t>(cycles - 2 * m.window + 1), 1.0);
    m.specialisation_retrievals = m.specialisation;
    const double r0 = 1.0 - 1.0 / robots;
    m.diversity.assign(static_cast<size_t>(cycles + 1), robots == 4 ? 0.984 : 0.958);
    m.diversity.front() = r0;
    m.diversity_rise = 10;
    m.has_telemetry = true;
    m.rw_times.assign(static_cast<size_t>(cycles), 20.0);
    m.rw_time_first = 40.0;
    m.rw_time_last = 20.0;
    m.space_first = 3.0;
    m.space_last = 1.5;
    m.target_distances = "BY = 1.98, BR = 2.49, BV = 0.76, YR = 1.53, YV = 2.05, RV = 2.03";
    return r;
  }
  // R_{B,V} - R_Y - R_R.
  static SynthRun Three(const std::string& arena, const std::string& cls, uint64_t seed,
                        int cycles = 120) {
    SynthRun r = Make(arena, cls, 3, seed, cycles);
    r.m.solution = {{1, 4}, {2}, {3}};
    return r;
  }
  // One colour each.
  static SynthRun Four(const std::string& arena, const std::string& cls, uint64_t seed,
                       int cycles = 120) {
    SynthRun r = Make(arena, cls, 4, seed, cycles);
    r.m.solution = {{1}, {2}, {3}, {4}};
    return r;
  }
  // Every threshold still >= I_ina at the end: D stays at D(0).
  void Unspecialise() { m.diversity.back() = m.diversity.front(); }
  // S(w) by whole cycles reaches 1 in the window ending at Rw `at` (0.5 before).
  void ConvergeAt(int at) {
    for (size_t j = 0; j < m.specialisation.size(); ++j) {
      m.specialisation[j] = m.window + static_cast<int>(j) >= at ? 1.0 : 0.5;
    }
  }
};

// A campaign of such runs and its claims, evaluated (with their readings) when first asked.
class Campaign {
 public:
  void Add(const SynthRun& r) {
    in_.runs.push_back({"run" + std::to_string(in_.runs.size()), "", r.m, r.variant});
    claims_.reset();
  }
  const std::vector<Claim>& claims() {
    if (!claims_) claims_ = EvaluateClaims(in_);
    return *claims_;
  }
  const ReportInput& input() const { return in_; }
  const Claim* Find(const std::string& id) {
    for (const Claim& c : claims()) {
      if (c.id == id) return &c;
    }
    return nullptr;
  }
  const Claim& Get(const std::string& id) {
    static const Claim kNone;
    const Claim* c = Find(id);
    return c ? *c : kNone;
  }
  // "agrees", ..., "missing" for no such claim.
  std::string Verdict(const std::string& id) {
    const Claim* c = Find(id);
    return c ? VerdictName(c->verdict) : "missing";
  }
  std::string Figure(const std::string& id) {
    const Claim* c = Find(id);
    return c ? c->figure : "missing";
  }

 private:
  ReportInput in_;
  std::optional<std::vector<Claim>> claims_;
};

}  // namespace bioforage::report::testing_claims

#endif  // BIOFORAGE_TESTS_UNIT_APP_CLAIMS_FIXTURES_H_
