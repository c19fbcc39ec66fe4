#include "app/runs/runs.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "core/colours.h"

namespace bioforage::campaign {

std::string FormatAlpha(double alpha) {
  char buf[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, alpha);
    if (std::strtod(buf, nullptr) == alpha) break;
  }
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string LtmReadingName(int ltm_mode) {
  switch (ltm_mode) {
    case config::Brain::LTM_RAMP:
      return "ramp";
    case config::Brain::LTM_OFF:
      return "off";
    case config::Brain::LTM_LOSS_COUNT:
      return "count";
    default:
      return "";
  }
}

std::string LtmSuffix(int ltm_mode) {
  if (ltm_mode == config::Brain::LTM_OFF) return "-ltmoff";
  const std::string name = LtmReadingName(ltm_mode);
  return name.empty() ? "" : "-" + name;
}

std::string NormalisedSequence(const std::vector<config::Colour>& colours) {
  std::string out;
  for (config::Colour c : colours) {
    if (!out.empty()) out += "-";
    out += Letter(c);
  }
  return out;
}

std::string RunId(const std::string& arena, int robots, const std::string& sequence, double alpha,
                  uint64_t seed) {
  std::string name;
  for (char c : arena) {
    name += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.') ? c : '_';
  }
  std::string seq;
  for (char c : sequence) {
    if (std::isalnum(static_cast<unsigned char>(c))) seq += c;
  }
  return name + "-r" + std::to_string(robots) + "-" + seq + "-a" + FormatAlpha(alpha) + "-s" +
         std::to_string(seed);
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  auto bad = [&]() {
    return std::invalid_argument("--shard wants i/n with 0 <= i < n, got \"" + text + "\"");
  };
  if (slash == std::string::npos) throw bad();
  Shard shard;
  try {
    size_t used = 0;
    const std::string a = text.substr(0, slash);
    const std::string b = text.substr(slash + 1);
    shard.index = std::stoi(a, &used);
    if (used != a.size()) throw bad();
    shard.count = std::stoi(b, &used);
    if (used != b.size()) throw bad();
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) throw bad();
  return shard;
}

std::vector<size_t> ShardIndices(size_t total, const Shard& shard) {
  std::vector<size_t> out;
  for (size_t i = 0; i < total; ++i) {
    if (i % static_cast<size_t>(shard.count) == static_cast<size_t>(shard.index)) out.push_back(i);
  }
  return out;
}

std::vector<std::string> ShardFolders(const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::vector<std::pair<int, std::string>> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(out_dir) / "shards", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    if (!fs::is_directory(entry.path() / "runs", ec)) continue;
    found.emplace_back(std::stoi(name), entry.path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& [index, dir] : found) out.push_back(std::move(dir));
  return out;
}

}  // namespace bioforage::campaign
