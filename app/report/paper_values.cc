#include "app/report/paper_values.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/report/claims_rules.h"
#include "core/config.h"

namespace bioforage::report {
namespace {

std::vector<std::string> Split(const std::string& id) {
  std::vector<std::string> parts;
  std::stringstream in(id);
  std::string part;
  while (std::getline(in, part, '/')) parts.push_back(part);
  return parts;
}

int ToInt(const std::string& s) {
  try {
    return std::stoi(s);
  } catch (const std::exception&) {
    return -1;
  }
}

// The distance of two targets from "BY = 1.98, BR = 2.49, ..." (either order of the letters).
double Distance(const std::string& listing, std::string pair) {
  std::sort(pair.begin(), pair.end());
  std::stringstream in(listing);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) continue;
    std::string name;
    for (char ch : item.substr(0, eq)) {
      if (ch != ' ') name += ch;
    }
    std::sort(name.begin(), name.end());
    if (name == pair) return std::stod(item.substr(eq + 1));
  }
  return std::nan("");
}

// Ours for one id, as paper_values.h lists them.
Interval Ours(const ReportInput& input, const std::vector<std::string>& p) {
  using claims::Runs;
  auto where = [&](auto pred) { return Select(input, pred); };
  if (p.size() == 4 && p[0] == "s_start") {
    const bool retrievals = p[1] == "retrievals";
    const Runs runs = where([&](const RunMetrics& m) {
      return claims::IsStm(m) && m.arena_class == p[2] && m.robots == ToInt(p[3]);
    });
    return Bootstrap(Values(runs,
                            [&](const RunMetrics& m) {
                              const auto& s =
                                  retrievals ? m.specialisation_retrievals : m.specialisation;
                              return s.empty() ? std::nan("") : s.front();
                            }),
                     MeanOf);
  }
  if (p.size() == 2 && p[0] == "a5_rw_convergence") {
    int left_out = 0;
    const Runs runs =
        claims::Specialised(where([&](const RunMetrics& m) {
                              return claims::IsStm(m) && m.arena == "A5" && m.robots == ToInt(p[1]);
                            }),
                            &left_out);
    return Bootstrap(Values(runs,
                            [](const RunMetrics& m) {
                              const int k = claims::RwTimeSettledAt(m);
                              return k < 0 ? std::nan("") : static_cast<double>(k);
                            }),
                     MedianOf);
  }
  if (p.size() == 2 && (p[0] == "d_start" || p[0] == "d_final_ltm")) {
    const bool start = p[0] == "d_start";
    const Runs runs = where(
        [&](const RunMetrics& m) { return m.robots == ToInt(p[1]) && (start || m.alpha < 1.0); });
    return Bootstrap(Values(runs,
                            [&](const RunMetrics& m) {
                              if (m.diversity.empty()) return std::nan("");
                              return start ? m.diversity.front() : m.diversity.back();
                            }),
                     MeanOf);
  }
  if (p.size() == 3 && p[0] == "distance") {
    for (const ReportRun& r : input.runs) {
      if (r.metrics.arena == p[1])
        return Bootstrap({Distance(r.metrics.target_distances, p[2])}, MeanOf);
    }
  }
  return {};
}

}  // namespace

std::vector<PaperComparison> ReadPaperValues(const std::string& path) {
  nlohmann::json js;
  try {
    js = nlohmann::json::parse(ReadFileOrThrow(path));
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path, 0, std::string("not JSON: ") + e.what());
  }
  if (js.value("format", "") != "bioforage-paper-values/1" || !js.contains("values")) {
    throw ConfigError(path, 0, "not a bioforage-paper-values/1 file");
  }
  std::vector<PaperComparison> out;
  for (const auto& v : js.at("values")) {
    PaperComparison c;
    try {
      c.id = v.at("id").get<std::string>();
      c.paper = v.at("value").get<double>();
      c.what = v.value("what", c.id);
      c.source = v.at("source").get<std::string>();
      c.note = v.value("note", "");
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(path, 0, std::string("a value without id, value or source: ") + e.what());
    }
    out.push_back(std::move(c));
  }
  return out;
}

void CompareWithPaper(const ReportInput& input, std::vector<PaperComparison>* values) {
  for (PaperComparison& c : *values) {
    c.ours = Ours(input, Split(c.id));
    c.difference = {c.ours.estimate - c.paper, c.ours.lo - c.paper, c.ours.hi - c.paper};
  }
}

}  // namespace bioforage::report
