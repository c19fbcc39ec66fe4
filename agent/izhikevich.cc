#include "agent/izhikevich.h"

#include <cmath>

namespace bioforage::agent {

double RestingPotential(const IzhikevichParams& p) {
  const double k = 5.0 - p.b;
  return (-k - std::sqrt(k * k - 4.0 * 0.04 * 140.0)) / (2.0 * 0.04);
}

double SaddleNodeCurrent(const IzhikevichParams& p) {
  const double k = 5.0 - p.b;
  return k * k / (4.0 * 0.04) - 140.0;
}

IzhikevichNeuron::IzhikevichNeuron(const IzhikevichParams& params) : p_(params) { Reset(); }

void IzhikevichNeuron::Reset() {
  v_ = RestingPotential(p_);
  u_ = p_.b * v_;
}

bool IzhikevichNeuron::Step(double input, double dt_ms) {
  IntegrateSubthreshold(v_, u_, input, dt_ms, p_);
  if (v_ >= p_.v_peak) {
    v_ = p_.c;
    u_ += p_.d;
    return true;
  }
  return false;
}

int CountSpikes(const IzhikevichParams& p, double input, double dt_ms, double duration_ms,
                double skip_ms) {
  IzhikevichNeuron n(p);
  const int steps = static_cast<int>(std::lround(duration_ms / dt_ms));
  const int skip = static_cast<int>(std::lround(skip_ms / dt_ms));
  int count = 0;
  for (int i = 0; i < steps; ++i) {
    if (n.Step(input, dt_ms) && i >= skip) ++count;
  }
  return count;
}

}  // namespace bioforage::agent
