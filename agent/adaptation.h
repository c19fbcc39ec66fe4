// Threshold adaptation of the vision neurons (paper eqs. 3 to 5): the Short-Term Memory (STM)
// of the colours this robot retrieved since the last reward, the Long-Term Memory (LTM) window
// of the last N rewards, and the bias g_a V_th each S&SM's threshold-adaptation neuron T_aN
// applies to its vision neurons. Usable alone: no network, no config beyond config::Brain.
#ifndef BIOFORAGE_AGENT_ADAPTATION_H_
#define BIOFORAGE_AGENT_ADAPTATION_H_

#include <cstdint>
#include <deque>
#include <vector>

#include "core/proto/config.pb.h"

namespace bioforage::agent {

struct AdaptationParams {
  double alpha = 1.0;              // eq. 3: 1 = STM only, 0.5 = STM + LTM
  double dv_depolarise = 1.8;      // dV_D of eq. 4
  double dv_hyperpolarise = -0.6;  // dV_H of eq. 4
  double vth_initial = 20.0;       // g_a V_th at start
  double vth_min = 0.0;            // bounds of g_a V_th
  double vth_max = 22.0;
  double i_ina = 14.0;    // below it a colour's vision neurons are silent
  int ltm_window = 5;     // N of eq. 5, Rw events
  double ltm_gain = 0.2;  // m of eq. 5
  config::Brain::LtmMode ltm_mode = config::Brain::LTM_LOSS_HISTORY;
  double hunger_after_s = 0.0;     // T_s of the hunger rule, s; 0: off
  double hunger_rate_per_s = 0.1;  // h of the hunger rule, per s

  static AdaptationParams FromConfig(const config::Brain& brain);
};

class ThresholdAdaptation {
 public:
  ThresholdAdaptation(int colours, const AdaptationParams& params);

  // The robot's own target sensor showed colour `index` (the S&SM's target neuron spiked):
  // the colour goes into the STM.
  void Retrieved(int index);

  // The global reward Rw: for each colour, dV_STM = dV_D if it is in the STM, else dV_H
  // (eq. 4); its sign enters the LTM window (the last N rewards, this one included); then
  // V_th <- clamp(V_th + alpha dV_STM + (1 - alpha) dV_LTM, vth_min, vth_max) (eq. 3), rounded
  // to 1e-9 (no drift from repeated decimal steps), and the STM is emptied.
  void OnReward();

  // Hunger (docs/model.md), a homeostatic drive that needs only the Rw every robot receives:
  // one control period of `dt_s` simulated seconds has passed. Once the time since the last
  // Rw (or the start), counted in ticks x dt_s, exceeds hunger_after_s > 0, every threshold below
  // I_ina rises by hunger_rate_per_s dt_s, capped at I_ina (rounded to 1e-9); thresholds at or
  // above I_ina are left alone. Returns whether a threshold changed. OnReward resets the starvation
  // clock.
  bool Tick(double dt_s);
  // Ticks since the last Rw (or the start).
  int64_t ticks_since_rw() const { return since_rw_ticks_; }

  // dV_LTM of eq. 5 for a window of signs (+1 won, -1 lost, oldest first), per ltm_mode:
  //   LTM_LOSS_HISTORY: -H(-(m / N) sum) = -1 if the window holds more losses than wins, else 0
  //   LTM_RAMP:         -(m / N) max(0, -sum), H read as the ramp x H(x)
  //   LTM_LOSS_COUNT:   -(losses in the window) / N, H applied to each reward's sign
  //   LTM_OFF:          0
  double LtmTerm(const std::deque<int>& window) const;

  int size() const { return static_cast<int>(vth_.size()); }
  const std::vector<double>& thresholds() const { return vth_; }
  double threshold(int index) const { return vth_[index]; }
  // g_a V_th >= I_ina: the colour still attracts (its vision neurons can fire).
  bool attractive(int index) const { return vth_[index] >= p_.i_ina; }
  const std::vector<bool>& stm() const { return stm_; }
  const std::deque<int>& ltm(int index) const { return ltm_[index]; }
  // The terms of the last reward, per colour (zero before the first).
  const std::vector<double>& last_dv_stm() const { return last_stm_; }
  const std::vector<double>& last_dv_ltm() const { return last_ltm_; }
  const AdaptationParams& params() const { return p_; }

  // Restores learned state; throws std::invalid_argument if sizes or values are out of range.
  // A window longer than N keeps its last N events.
  void SetState(const std::vector<double>& thresholds, const std::vector<std::deque<int>>& ltm);

 private:
  AdaptationParams p_;
  std::vector<double> vth_;
  std::vector<bool> stm_;
  std::vector<std::deque<int>> ltm_;
  std::vector<double> last_stm_;
  std::vector<double> last_ltm_;
  int64_t since_rw_ticks_ = 0;  // Tick calls since the last Rw (or the start)
};

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_ADAPTATION_H_
