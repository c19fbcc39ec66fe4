#include "agent/adaptation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bioforage::agent {

AdaptationParams AdaptationParams::FromConfig(const config::Brain& b) {
  AdaptationParams p;
  p.alpha = b.alpha();
  p.dv_depolarise = b.dv_depolarise();
  p.dv_hyperpolarise = b.dv_hyperpolarise();
  p.vth_initial = b.vth_initial();
  p.vth_min = b.vth_min();
  p.vth_max = b.vth_max();
  p.i_ina = b.i_ina();
  p.ltm_window = b.ltm_window();
  p.ltm_gain = b.ltm_gain();
  p.ltm_mode = b.ltm_mode();
  p.hunger_after_s = b.hunger_after_s();
  p.hunger_rate_per_s = b.hunger_rate_per_s();
  return p;
}

ThresholdAdaptation::ThresholdAdaptation(int colours, const AdaptationParams& params) : p_(params) {
  if (colours < 1) throw std::invalid_argument("threshold adaptation needs a colour");
  if (p_.ltm_window < 1) throw std::invalid_argument("the LTM window must hold >= 1 event");
  if (!(p_.vth_min <= p_.vth_initial && p_.vth_initial <= p_.vth_max)) {
    throw std::invalid_argument("threshold adaptation needs vth_min <= vth_initial <= vth_max");
  }
  vth_.assign(colours, p_.vth_initial);
  stm_.assign(colours, false);
  ltm_.assign(colours, {});
  last_stm_.assign(colours, 0.0);
  last_ltm_.assign(colours, 0.0);
}

void ThresholdAdaptation::Retrieved(int index) {
  if (index < 0 || index >= size()) throw std::out_of_range("no such colour");
  stm_[index] = true;
}

double ThresholdAdaptation::LtmTerm(const std::deque<int>& window) const {
  int sum = 0, losses = 0;
  for (int s : window) {
    sum += s;
    losses += s < 0 ? 1 : 0;  // H(-(m / N) sign) of one reward: 1 for a loss
  }
  const double x = -(p_.ltm_gain / p_.ltm_window) * sum;  // the argument of H in eq. 5
  switch (p_.ltm_mode) {
    case config::Brain::LTM_LOSS_HISTORY:
      return x > 0 ? -1.0 : 0.0;  // H(0) = 0: a tie does not hyperpolarise
    case config::Brain::LTM_RAMP:
      return x > 0 ? -x : 0.0;
    case config::Brain::LTM_LOSS_COUNT:
      return -static_cast<double>(losses) / p_.ltm_window;
    case config::Brain::LTM_OFF:
    default:
      return 0.0;
  }
}

bool ThresholdAdaptation::Tick(double dt_s) {
  ++since_rw_ticks_;
  if (p_.hunger_after_s <= 0 || since_rw_ticks_ * dt_s <= p_.hunger_after_s) return false;
  bool changed = false;
  for (double& v : vth_) {
    if (v >= p_.i_ina) continue;
    const double raised = std::round((v + p_.hunger_rate_per_s * dt_s) * 1e9) / 1e9;
    v = std::min(raised, p_.i_ina);
    changed = true;
  }
  return changed;
}

void ThresholdAdaptation::OnReward() {
  since_rw_ticks_ = 0;
  for (int i = 0; i < size(); ++i) {
    const double dv_stm = stm_[i] ? p_.dv_depolarise : p_.dv_hyperpolarise;
    std::deque<int>& window = ltm_[i];
    window.push_back(dv_stm > 0 ? 1 : (dv_stm < 0 ? -1 : 0));
    while (static_cast<int>(window.size()) > p_.ltm_window) window.pop_front();
    const double dv_ltm = LtmTerm(window);
    // Rounded to 1e-9 so that the paper's decimal steps stay exact: 20 - 10 x 0.6 is 14,
    // which attracts, not 13.999999999999993, which would not.
    const double v = vth_[i] + p_.alpha * dv_stm + (1.0 - p_.alpha) * dv_ltm;
    vth_[i] = std::clamp(std::round(v * 1e9) / 1e9, p_.vth_min, p_.vth_max);
    last_stm_[i] = dv_stm;
    last_ltm_[i] = dv_ltm;
    stm_[i] = false;
  }
}

void ThresholdAdaptation::SetState(const std::vector<double>& thresholds,
                                   const std::vector<std::deque<int>>& ltm) {
  if (static_cast<int>(thresholds.size()) != size() || static_cast<int>(ltm.size()) != size()) {
    throw std::invalid_argument("state for " + std::to_string(thresholds.size()) +
                                " colours, expected " + std::to_string(size()));
  }
  for (double v : thresholds) {
    if (!std::isfinite(v) || v < p_.vth_min || v > p_.vth_max) {
      throw std::invalid_argument("threshold " + std::to_string(v) + " outside [" +
                                  std::to_string(p_.vth_min) + ", " + std::to_string(p_.vth_max) +
                                  "]");
    }
  }
  for (const std::deque<int>& w : ltm) {
    for (int s : w) {
      if (s < -1 || s > 1) throw std::invalid_argument("LTM entries must be -1, 0 or +1");
    }
  }
  vth_ = thresholds;
  ltm_ = ltm;
  for (std::deque<int>& w : ltm_) {
    while (static_cast<int>(w.size()) > p_.ltm_window) w.pop_front();
  }
  std::fill(stm_.begin(), stm_.end(), false);
}

}  // namespace bioforage::agent
