// The paper's neuron (section 2.2, eqs. 1 and 2): Izhikevich's simple model with the class I
// parameters a = 0.02, b = -0.1, c = -55, d = 6, time unit 1 ms.
//
//   dv/dt = 0.04 v^2 + 5 v + 140 - u + I        (eq. 1; I includes the adaptation bias g_a V_th)
//   du/dt = a (b v - u)
//   if v >= v_peak: v <- c, u <- u + d          (eq. 2; v_peak = 30 mV, see docs/model.md)
//
// Integrated as in Izhikevich's reference code: v in two half steps of dt / 2, then u in one
// step of dt, then the spike test.
#ifndef BIOFORAGE_AGENT_IZHIKEVICH_H_
#define BIOFORAGE_AGENT_IZHIKEVICH_H_

#include <algorithm>
#include <type_traits>

namespace bioforage::agent {

struct IzhikevichParams {
  double a = 0.02;       // 1/ms, recovery rate
  double b = -0.1;       // 1, sensitivity of u to v
  double c = -55.0;      // mV, reset potential
  double d = 6.0;        // mV/ms, recovery jump after a spike
  double v_peak = 30.0;  // mV, spike cut-off (the paper prints 0.03; read as 30 mV)
  // mV: v is kept at or above this after each half step. Not in the paper: a guard of the
  // integration. Below -112.5 mV a half step of 0.5 ms overshoots (|0.5 (0.08 v + 5)| > 2), and
  // a neuron whose u has grown large (it fired at every step under a strong input) can then be
  // thrown from the reset c below that and on past v_peak within one step, and so "fire" at
  // every step forever, whatever its input (docs/model.md, "The neuron"). The input floor keeps
  // an inhibited neuron at rest at about -103 mV, above this guard, so it never acts otherwise.
  double v_min = -110.0;
};

// The resting state for zero input: the stable fixed point of eq. (1) with I = 0,
// v = (-(5 - b) - sqrt((5 - b)^2 - 4 * 0.04 * 140)) / (2 * 0.04), u = b v.
// (-87.5 mV, 8.75 for the paper's parameters.)
double RestingPotential(const IzhikevichParams& p);

// The smallest constant input current for which eq. (1) has no fixed point: the saddle-node
// bifurcation of the v- and u-nullclines, (5 - b)^2 - 4 * 0.04 * (140 + I) = 0, i.e.
// I* = (5 - b)^2 / 0.16 - 140 (22.5625 for b = -0.1). Class I: the neuron fires, at a rate
// growing from zero, for any constant input above I*, and rests below it.
double SaddleNodeCurrent(const IzhikevichParams& p);

// The sub-threshold part of one step of dt ms (before the spike test of eq. 2), as in
// Izhikevich's reference code: v twice by dt / 2 "for numerical stability", then u. For one
// neuron (double) or, element-wise, a population (Eigen arrays): the same operations in the
// same order, so both give the same numbers.
// Each half step is followed by the guard v >= p.v_min.
template <class V, class U, class I>
void IntegrateSubthreshold(V& v, U& u, const I& input, double dt_ms, const IzhikevichParams& p) {
  const double h = 0.5 * dt_ms;
  auto guard = [&p](V& x) {
    if constexpr (std::is_arithmetic_v<V>) {
      x = std::max(x, p.v_min);
    } else {
      x = x.max(p.v_min);
    }
  };
  v += h * (0.04 * v * v + 5.0 * v + 140.0 - u + input);
  guard(v);
  v += h * (0.04 * v * v + 5.0 * v + 140.0 - u + input);
  guard(v);
  u += dt_ms * p.a * (p.b * v - u);
}

class IzhikevichNeuron {
 public:
  explicit IzhikevichNeuron(const IzhikevichParams& params = {});

  // Back to rest (RestingPotential, u = b v).
  void Reset();

  // Advances by dt ms with input current `input`; returns true if the neuron spiked (v reached
  // v_peak during the step; v and u are then reset per eq. 2).
  bool Step(double input, double dt_ms);

  double v() const { return v_; }
  double u() const { return u_; }
  void set_state(double v, double u) {
    v_ = v;
    u_ = u;
  }
  const IzhikevichParams& params() const { return p_; }

 private:
  IzhikevichParams p_;
  double v_ = 0.0;
  double u_ = 0.0;
};

// Spikes of a neuron started at rest and held at a constant input for duration_ms, counted
// after skip_ms (to measure the steady rate). Used to calibrate the read-out.
int CountSpikes(const IzhikevichParams& p, double input, double dt_ms, double duration_ms,
                double skip_ms = 0.0);

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_IZHIKEVICH_H_
