#include "world/retrieval.h"

#include <algorithm>

namespace bioforage::world {

RetrievalRule::RetrievalRule(config::Retrieval::Rule rule, int robots)
    : rule_(rule), armed_(std::max(0, robots), true) {}

void RetrievalRule::Activate(const std::vector<bool>& on) {
  const bool enter = rule_ == config::Retrieval::RETRIEVAL_ENTER;
  for (size_t i = 0; i < armed_.size(); ++i) {
    armed_[i] = !enter || i >= on.size() || !on[i];
  }
}

void RetrievalRule::Update(const std::vector<bool>& on) {
  for (size_t i = 0; i < armed_.size(); ++i) {
    if (i >= on.size() || !on[i]) armed_[i] = true;
  }
}

void RetrievalRule::Retrieved(int robot) {
  if (rule_ != config::Retrieval::RETRIEVAL_ENTER) return;
  if (robot >= 0 && robot < static_cast<int>(armed_.size())) armed_[robot] = false;
}

bool RetrievalRule::armed(int robot) const {
  return robot >= 0 && robot < static_cast<int>(armed_.size()) && armed_[robot];
}

std::vector<int> RetrievalRule::Retrievers(std::vector<OnDisc> on_disc) const {
  std::erase_if(on_disc, [&](const OnDisc& o) { return !Allows(o); });
  std::sort(on_disc.begin(), on_disc.end(), &RetrievalRule::Precedes);
  std::vector<int> ids;
  ids.reserve(on_disc.size());
  for (const OnDisc& o : on_disc) ids.push_back(o.robot);
  return ids;
}

}  // namespace bioforage::world
