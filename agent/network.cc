#include "agent/network.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "core/types.h"
#include "core/util/stage_stats.h"

namespace bioforage::agent {

// --- ForagingNetwork ---------------------------------------------------------------------

namespace {

constexpr const char* kSide[3] = {"L", "C", "R"};

// Steady firing rate (Hz) of an isolated neuron at a constant input.
double RateAt(const ForagingParams& p, double current) {
  constexpr double kSkipMs = 500.0, kCountMs = 3000.0;
  return CountSpikes(p.neuron, current, p.dt_ms, kSkipMs + kCountMs, kSkipMs) / (kCountMs / 1000.0);
}

// The constant current at which an isolated neuron fires at `hz` (bisection; the rate grows
// with the current above the saddle-node current). hz <= 0 gives a current that keeps the
// neuron at rest.
double CurrentForRate(const ForagingParams& p, double hz) {
  const double rheobase = SaddleNodeCurrent(p.neuron);
  if (hz <= 0) return rheobase - 10.0;
  double lo = rheobase, hi = rheobase + 600.0;
  if (RateAt(p, hi) < hz) throw std::invalid_argument("output rate out of reach");
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (RateAt(p, mid) < hz ? lo : hi) = mid;
  }
  return hi;
}

// Interval (ms) between the first two spikes of an isolated neuron started at rest; a huge
// value if it does not spike twice within limit_ms.
double FirstInterval(const ForagingParams& p, double current, double limit_ms) {
  IzhikevichNeuron n(p.neuron);
  double first = -1;
  const int steps = static_cast<int>(limit_ms / p.dt_ms);
  for (int i = 0; i < steps; ++i) {
    if (n.Step(current, p.dt_ms)) {
      const double t = i * p.dt_ms;
      if (first < 0) {
        first = t;
      } else {
        return t - first;
      }
    }
  }
  return 1e9;
}

// The constant current giving an isolated neuron this interspike interval (ms).
double CurrentForInterval(const ForagingParams& p, double interval_ms) {
  const double rheobase = SaddleNodeCurrent(p.neuron);
  double lo = rheobase, hi = rheobase + 50.0;
  const double limit = 4.0 * interval_ms + 1000.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (FirstInterval(p, mid, limit) > interval_ms ? lo : hi) = mid;
  }
  return hi;
}

// The inputs of a one-colour calibration network that sees and feels nothing.
NetworkInputs NothingSensed() {
  NetworkInputs in;
  in.vision.assign(1, {0, 0, 0});
  in.target.assign(1, 0);
  return in;
}

struct SearchRun {
  double step_deg = 0;   // mean clockwise rotation per search step (per spike of K), deg
  double rotate_ms = 0;  // mean time S fires per step, ms
  int steps = 0;
};

// Runs the network with nothing seen or felt for 20 s and measures its search steps from the
// read-out, from the first spike of K on.
SearchRun MeasureSearch(const ForagingParams& p, double wheel_base_m) {
  ForagingNetwork net(std::vector<char>{'B'}, p);
  const NetworkInputs in = NothingSensed();
  const double tick_ms = p.steps_per_tick * p.dt_ms;
  const int ticks = static_cast<int>(20000.0 / tick_ms);
  SearchRun r;
  double angle = 0, active_ms = 0;
  int last_k_tick = -1;
  double angle_at_k = 0, active_at_k = 0;
  for (int i = 0; i < ticks; ++i) {
    const std::array<double, 2> w = net.Step(in);
    if (net.last_tick_spikes(net.k()) > 0) {
      if (r.steps == 0 && last_k_tick < 0) {
        angle = active_ms = 0;  // count from the first step on
      } else {
        ++r.steps;
        angle_at_k = angle;
        active_at_k = active_ms;
      }
      last_k_tick = i;
    }
    angle += (w[0] - w[1]) / wheel_base_m * tick_ms / 1000.0;  // clockwise positive, rad
    if (net.last_tick_spikes(net.s()) > 0) active_ms += tick_ms;
  }
  if (r.steps > 0) {
    r.step_deg = angle_at_k / r.steps * 180.0 / std::numbers::pi;
    r.rotate_ms = active_at_k / r.steps;
  }
  return r;
}

// Runs the network with nothing seen or felt and the escape after one rotation; returns the
// path (m, from the read-out) of its first escape move, 0 if none came within 20 s.
double MeasureEscape(ForagingParams p) {
  p.escape_after_turns = 1;
  ForagingNetwork net(std::vector<char>{'B'}, p);
  const NetworkInputs in = NothingSensed();
  const double tick_s = p.steps_per_tick * p.dt_ms / 1000.0;
  double path = 0;
  bool started = false;
  for (int i = 0; i < static_cast<int>(20.0 / tick_s); ++i) {
    const std::array<double, 2> w = net.Step(in);
    const bool driven = net.last_tick_spikes(net.f()) > 0;
    if (started && !driven && net.last_tick_spikes(net.s()) > 0) break;  // searching again
    started = started || driven;
    if (started) path += std::max(0.0, (w[0] + w[1]) / 2.0) * tick_s;
  }
  return path;
}

// Which ticks MeasureOutputs averages over: all (after settling), those in which S fires at
// least 5 spikes (the search's rotations), or those in which F does and S is silent (the search's
// forward moves).
enum class Ticks { kAll, kSearchTurn, kSearchForward };

// Mean spike counts of O_L and O_R per tick while the network gets `in` (after 1 s to
// settle, over 4 s, or 12 s for the search's ticks).
std::array<double, 2> MeasureOutputs(const ForagingParams& p, const NetworkInputs& in,
                                     Ticks which) {
  ForagingParams q = p;
  // The forward move's weights are fitted with F firing tonically, also when it only makes the
  // leave move (F silent unless a retrieval drives it).
  if (which == Ticks::kSearchForward) q.f_tonic = true;
  ForagingNetwork net(std::vector<char>{'B'}, q);
  net.SetThresholds({p.vth_reference});
  const double tick_ms = p.steps_per_tick * p.dt_ms;
  const int settle = static_cast<int>(std::ceil(1000.0 / tick_ms));
  const int ticks =
      static_cast<int>(std::ceil((which == Ticks::kAll ? 4000.0 : 12000.0) / tick_ms));
  std::array<double, 2> sum{};
  int used = 0;
  for (int i = 0; i < settle + ticks; ++i) {
    net.Step(in);
    if (i < settle) continue;
    const uint32_t s = net.last_tick_spikes(net.s());
    if (which == Ticks::kSearchTurn && s < 5) continue;
    if (which == Ticks::kSearchForward && (s > 0 || net.last_tick_spikes(net.f()) < 5)) continue;
    ++used;
    for (int side = 0; side < 2; ++side) sum[side] += net.last_tick_spikes(net.o(side));
  }
  if (used == 0) return {0.0, 0.0};
  return {sum[0] / used, sum[1] / used};
}

// Fits one driver's two weights *w (into *p) so that the whole network, given `in`, drives the
// wheels at `speed` over the ticks `which` selects: secant steps from the isolated neuron's
// f-I slope, until within 4 mm/s.
void FitDriver(ForagingParams* p, std::array<double, 2>* w, const std::array<double, 2>& speed,
               const NetworkInputs& in, Ticks which) {
  const double tick_s = p->steps_per_tick * p->dt_ms / 1000.0;
  std::array<double, 2> wanted{}, slope{}, last_w{}, last_rate{};
  // Per side, the weights seen to give a rate below and above the wanted one: once both are
  // known the next weight lies between them (the rate can rise steeply with the weight, where
  // secants alone overshoot back and forth).
  std::array<std::optional<std::pair<double, double>>, 2> below, above;  // (w, rate)
  for (int side = 0; side < 2; ++side) {
    wanted[side] = p->measured_baseline_hz + speed[side] / p->wheel_gain;
    // First guess of dI/drate from the isolated neuron; then secants through the network.
    slope[side] = (CurrentForRate(*p, wanted[side] + 20.0) -
                   CurrentForRate(*p, std::max(wanted[side] - 20.0, 1.0))) /
                  (wanted[side] + 20.0 - std::max(wanted[side] - 20.0, 1.0));
  }
  for (int iter = 0; iter < 16; ++iter) {
    const std::array<double, 2> counts = MeasureOutputs(*p, in, which);
    std::array<double, 2> rate{}, error{};
    double worst = 0;
    for (int side = 0; side < 2; ++side) {
      rate[side] = counts[side] / tick_s;
      error[side] = wanted[side] - rate[side];
      if (wanted[side] > 0) worst = std::max(worst, std::abs(error[side]));
    }
    if (worst * p->wheel_gain < 0.004) break;  // within 4 mm/s
    for (int side = 0; side < 2; ++side) {
      if (wanted[side] <= 0) continue;  // silent: any strong inhibition does
      double& wx = (*w)[side];
      if (iter > 0 && std::abs(rate[side] - last_rate[side]) > 1.0) {
        const double secant = (wx - last_w[side]) / (rate[side] - last_rate[side]);
        if (secant > 0) slope[side] = std::clamp(secant, 0.5 * slope[side], 4.0 * slope[side]);
      }
      last_w[side] = wx;
      last_rate[side] = rate[side];
      (error[side] > 0 ? below : above)[side] = std::pair{wx, rate[side]};
      if (below[side] && above[side]) {
        const auto [w0, r0] = *below[side];
        const auto [w1, r1] = *above[side];
        wx = w0 + std::clamp((wanted[side] - r0) / (r1 - r0), 0.1, 0.9) * (w1 - w0);
      } else {
        wx += slope[side] * error[side];
      }
    }
  }
}

}  // namespace

ForagingParams ForagingNetwork::Calibrate(ForagingParams p, double forward_mps, double turn_mps,
                                          double search_turn_deg, double wheel_base_m,
                                          double search_forward_m) {
  if (!(search_forward_m >= 0)) throw std::invalid_argument("search forward move must be >= 0");
  if (!(forward_mps > 0) || !(turn_mps > 0) || !(search_turn_deg > 0) || !(wheel_base_m > 0)) {
    throw std::invalid_argument("forward and turn speeds, search turn and wheel base must be > 0");
  }
  const double top = p.wheel_gain * p.baseline_hz;  // fastest speed the read-out can ask for
  if (forward_mps > top || turn_mps * 2.0 > top) {
    throw std::invalid_argument("wanted wheel speeds beyond the read-out's range");
  }
  const double f = forward_mps, t = turn_mps;
  p.speed_iv_c = {f, f};
  p.speed_iv_l = {-t, t};
  p.speed_iv_r = {t, -t};
  p.speed_s = {t, -t};
  p.speed_io_l = {2.0 * t, 0.0};
  p.speed_io_r = {0.0, 2.0 * t};
  p.speed_io_c = {-t / 3.0, -5.0 * t / 3.0};
  p.speed_f = {f, f};
  p.search_forward_m = search_forward_m;
  if (search_forward_m > 0) {
    // The forward move fills the pause between two rotations; distances interrupt it (S's
    // inhibition of IO_x ends soon after the rotation), so the robot avoids what is ahead.
    p.search_pause_ms = search_forward_m / f * 1000.0;
    p.tau_s_io = 100.0;
  }
  const double rheobase_f = SaddleNodeCurrent(p.neuron) - p.s_bias;
  if (p.escape_m > 0) {
    // F fires while w_t_f e^(-t / tau) exceeds its rheobase less s_bias: from E's spikes (after
    // the rotation, nothing seen) for escape_m at speed f.
    p.tau_e_f = p.escape_m / f * 1000.0 / std::log(p.w_t_f / rheobase_f);
  }
  if (p.leave_m > 0) {
    // F fires while w_t_f e^(-t / tau) exceeds its rheobase less s_bias: from the end of IV_x's
    // inhibition (leave_delay_ms after the target vanished) for leave_m at speed f.
    p.tau_t_f = (p.leave_delay_ms + p.leave_m / f * 1000.0) / std::log(p.w_t_f / rheobase_f);
  }

  // Read-out: O_x's bias gives the baseline rate; each driver's weights give, with the driver
  // firing fast (synapse saturated), the rates whose read-out is the wanted wheel speeds.
  p.o_bias = CurrentForRate(p, p.baseline_hz);
  p.measured_baseline_hz = RateAt(p, p.o_bias);
  auto weights = [&](const std::array<double, 2>& speed) {
    std::array<double, 2> w{};
    for (int side = 0; side < 2; ++side) {
      w[side] = CurrentForRate(p, p.measured_baseline_hz + speed[side] / p.wheel_gain) - p.o_bias;
    }
    return w;
  };
  p.w_iv_c = weights(p.speed_iv_c);
  p.w_iv_l = weights(p.speed_iv_l);
  p.w_iv_r = weights(p.speed_iv_r);
  p.w_s = weights(p.speed_s);
  p.w_io_l = weights(p.speed_io_l);
  p.w_io_r = weights(p.speed_io_r);
  p.w_io_c = weights(p.speed_io_c);
  p.w_f = weights(p.speed_f);

  // Search: one rotation of search_turn_deg at turn speed t takes
  // T = angle * wheel_base / (2 t). S fires while the K -> S current w e^(-t / tau) exceeds
  // its rheobase, i.e. for tau ln(w / (I* - s_bias)): a first tau. K fires every T + pause.
  const double rheobase = SaddleNodeCurrent(p.neuron);
  const double rotate_ms =
      search_turn_deg * std::numbers::pi / 180.0 * wheel_base_m / (2.0 * t) * 1000.0;
  p.tau_k_s = rotate_ms / std::log(p.w_k_s / (rheobase - p.s_bias));
  p.k_bias = CurrentForInterval(p, rotate_ms + p.search_pause_ms);

  // In the network the drivers fire irregularly (their synapses onto O_x are not always
  // saturated): correct each driver's weights from the rates the whole network gives when
  // that driver alone is active, w += (dI/drate) (wanted rate - measured rate).
  struct Driver {
    std::array<double, 2>* w;
    const std::array<double, 2>* speed;
    NetworkInputs in;
    Ticks which;
  };
  const NetworkInputs none = NothingSensed();
  std::vector<Driver> drivers;
  auto add = [&](std::array<double, 2>* w, const std::array<double, 2>* speed, NetworkInputs in,
                 Ticks which) {
    drivers.push_back({w, speed, in, which});
  };
  NetworkInputs in = none;
  in.vision[0] = {0, 1, 0};
  add(&p.w_iv_c, &p.speed_iv_c, in, Ticks::kAll);
  in.vision[0] = {1, 0, 0};
  add(&p.w_iv_l, &p.speed_iv_l, in, Ticks::kAll);
  in.vision[0] = {0, 0, 1};
  add(&p.w_iv_r, &p.speed_iv_r, in, Ticks::kAll);
  add(&p.w_s, &p.speed_s, none, Ticks::kSearchTurn);
  if (search_forward_m > 0 || p.leave_m > 0 || p.escape_m > 0) {
    add(&p.w_f, &p.speed_f, none, Ticks::kSearchForward);
  }
  for (int x = 0; x < 3; ++x) {
    in = none;
    in.proximity[x] = 1.0;
    in.contact[x] = 1.0;
    add(x == 0 ? &p.w_io_l : (x == 1 ? &p.w_io_c : &p.w_io_r),
        x == 0 ? &p.speed_io_l : (x == 1 ? &p.speed_io_c : &p.speed_io_r), in, Ticks::kAll);
  }
  for (const Driver& d : drivers) FitDriver(&p, d.w, *d.speed, d.in, d.which);

  // Then correct tau (the rotation ramps up and down with S's rate) and K's period from the
  // steps the network actually makes.
  for (int iter = 0; iter < 6; ++iter) {
    const SearchRun run = MeasureSearch(p, wheel_base_m);
    if (run.steps < 2 || !(run.step_deg > 0)) break;
    p.tau_k_s *= std::clamp(search_turn_deg / run.step_deg, 0.5, 2.0);
    p.k_bias =
        CurrentForInterval(p, run.rotate_ms * search_turn_deg / run.step_deg + p.search_pause_ms);
    if (std::abs(run.step_deg - search_turn_deg) < 0.01 * search_turn_deg) break;
  }
  // The escape's length: F driven by E fires faster than the fitted forward move, so the
  // synapse's time constant is corrected from the path the network actually drives.
  for (int iter = 0; p.escape_m > 0 && iter < 4; ++iter) {
    const double path = MeasureEscape(p);
    if (!(path > 0)) break;
    p.tau_e_f *= std::clamp(p.escape_m / path, 0.5, 2.0);
    if (std::abs(path - p.escape_m) < 0.02 * p.escape_m) break;
  }
  // The rotation's gain with tau, for SetSearchTurns (S's onset and end take a fixed part).
  ForagingParams q = p, r = p;
  q.tau_k_s *= 0.75;
  r.tau_k_s *= 1.25;
  p.search_turn_gain_deg =
      (MeasureSearch(r, wheel_base_m).step_deg - MeasureSearch(q, wheel_base_m).step_deg) / 0.5;
  return p;
}

ForagingNetwork::ForagingNetwork(const std::vector<char>& letters, const ForagingParams& params)
    : p_(params), net_(params.neuron) {
  if (letters.empty()) throw std::invalid_argument("the network needs at least one colour");
  if (p_.steps_per_tick < 1 || !(p_.dt_ms > 0)) {
    throw std::invalid_argument("the network needs dt > 0 and at least one step per tick");
  }
  const double rheobase = SaddleNodeCurrent(p_.neuron);
  vision_gain_ = rheobase - p_.i_ina + p_.vision_margin;

  // Input layer.
  for (int x = 0; x < 3; ++x) c_[x] = net_.AddNeuron(std::string("C_") + kSide[x]);
  for (int x = 0; x < 3; ++x) d_[x] = net_.AddNeuron(std::string("D_") + kSide[x]);
  for (char letter : letters) {
    std::array<int, 3> v{};
    for (int x = 0; x < 3; ++x) {
      v[x] = net_.AddNeuron(std::string("V") + letter + "_" + kSide[x]);
    }
    v_.push_back(v);
    t_.push_back(net_.AddNeuron(std::string("T") + letter));
  }
  vth_.assign(letters.size(), 0.0);
  // Inter layer.
  for (int x = 0; x < 3; ++x) io_[x] = net_.AddNeuron(std::string("IO_") + kSide[x]);
  for (int x = 0; x < 3; ++x) iv_[x] = net_.AddNeuron(std::string("IV_") + kSide[x]);
  k_ = net_.AddNeuron("K", p_.k_bias);
  s_ = net_.AddNeuron("S", p_.s_bias);
  const bool escape = p_.escape_after_turns > 0;
  if (escape && !(p_.escape_m > 0 && p_.tau_e_f > 0)) {  // E drives F, which escape_m makes
    throw std::invalid_argument("the escape needs parameters calibrated with escape_m > 0");
  }
  // F exists for the forward moves: the search's, the leave move, the escape (also while the
  // escape is calibrated, escape_m > 0, before its count is set).
  if (p_.search_forward_m > 0 || p_.leave_m > 0 || p_.escape_m > 0) {
    f_ = net_.AddNeuron("F", p_.search_forward_m > 0 || p_.f_tonic ? p_.f_bias : p_.s_bias);
  }
  if (escape) e_ = net_.AddNeuron("E");  // silent unless the count drives it, like T
  // Output layer.
  o_[0] = net_.AddNeuron("O_L", p_.o_bias);
  o_[1] = net_.AddNeuron("O_R", p_.o_bias);
  for (int i = 0; i < net_.size(); ++i) {
    if (i < io_[0]) net_.set_noisy(i, true);  // sensory noise on the input layer
  }

  // Input -> inter.
  for (int x = 0; x < 3; ++x) {
    for (const std::array<int, 3>& v : v_) net_.AddSynapse(v[x], iv_[x], p_.w_v_iv, p_.tau_v_iv);
    net_.AddSynapse(d_[x], io_[x], p_.w_d_io, p_.tau_d_io);
    net_.AddSynapse(c_[x], io_[x], p_.w_c_io, p_.tau_c_io);
  }
  // Obstacles take precedence over targets; a target or an obstacle stops the search (S; the
  // clock K runs on, so the search resumes at K's next beat once they are gone).
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) net_.AddSynapse(io_[y], iv_[x], p_.w_io_iv, p_.tau_io_iv);
    net_.AddSynapse(iv_[y], s_, p_.w_iv_search, p_.tau_iv_search);
    if (p_.w_io_search != 0.0) net_.AddSynapse(io_[y], s_, p_.w_io_search, p_.tau_io_search);
  }
  net_.AddSynapse(io_[kCentre], io_[kLeft], p_.w_ioc_ios, p_.tau_ioc_ios);
  net_.AddSynapse(io_[kCentre], io_[kRight], p_.w_ioc_ios, p_.tau_ioc_ios);
  k_s_gate_ = net_.AddSynapse(k_, s_, p_.w_k_s, p_.tau_k_s);
  for (int x = 0; x < 3; ++x) net_.AddSynapse(s_, io_[x], p_.w_s_io, p_.tau_s_io);
  if (f_ >= 0) {
    // The forward move: only while S rests and nothing is seen or avoided.
    net_.AddSynapse(s_, f_, p_.w_inhibit_f, p_.tau_s_f);
    for (int y = 0; y < 3; ++y) {
      net_.AddSynapse(iv_[y], f_, p_.w_inhibit_f, p_.tau_inhibit_f);
      net_.AddSynapse(io_[y], f_, p_.w_inhibit_f, p_.tau_inhibit_f);
    }
  }
  if (f_ >= 0 && p_.leave_m > 0) {
    for (int t : t_) net_.AddSynapse(t, f_, p_.w_t_f, p_.tau_t_f);
  }
  if (e_ >= 0) net_.AddSynapse(e_, f_, p_.w_t_f, p_.tau_e_f);
  if (f_ >= 0 && (p_.leave_m > 0 || p_.escape_m > 0) && p_.search_forward_m <= 0) {
    // No rotation while leaving or escaping (when F is not also the search's tonic forward move).
    net_.AddSynapse(f_, s_, p_.w_inhibit_f, p_.tau_s_f);
  }
  // Inter -> output.
  auto to_o = [&](int pre, const std::array<double, 2>& w, double tau) {
    for (int side = 0; side < 2; ++side) {
      if (w[side] != 0.0) net_.AddSynapse(pre, o_[side], w[side], tau);
    }
  };
  to_o(iv_[kCentre], p_.w_iv_c, p_.tau_to_o);
  to_o(iv_[kLeft], p_.w_iv_l, p_.tau_to_o);
  to_o(iv_[kRight], p_.w_iv_r, p_.tau_to_o);
  to_o(s_, p_.w_s, p_.tau_to_o);
  if (f_ >= 0) to_o(f_, p_.w_f, p_.tau_to_o);
  to_o(io_[kLeft], p_.w_io_l, p_.tau_io_o);
  to_o(io_[kCentre], p_.w_io_c, p_.tau_io_o);
  to_o(io_[kRight], p_.w_io_r, p_.tau_io_o);

  net_.set_input_floor(p_.input_floor);
  // Let the tonically firing output neurons settle to their baseline rate.
  net_.Run(static_cast<int>(std::lround(p_.warmup_ms / p_.dt_ms)), p_.dt_ms);
  net_.ClearCounts();
  tick_counts_.assign(net_.size(), 0);
  before_.assign(net_.size(), 0);
}

void ForagingNetwork::SetThresholds(const std::vector<double>& g_a_vth) {
  if (g_a_vth.size() != v_.size()) throw std::invalid_argument("one threshold per S&SM");
  vth_ = g_a_vth;
  for (size_t c = 0; c < v_.size(); ++c) {
    for (int x = 0; x < 3; ++x) net_.set_bias(v_[c][x], vth_[c]);
  }
}

void ForagingNetwork::SetSearchTurns(const SearchTurnAngles& turns) {
  turns_ = turns;
  DrawNextTurn();
}

void ForagingNetwork::DrawNextTurn() {
  next_turn_deg_ = turns_->Next();
  const double gain = p_.search_turn_gain_deg > 0 ? p_.search_turn_gain_deg : turns_->mean_deg();
  net_.RetimeGate(k_s_gate_,
                  p_.tau_k_s * std::max(0.1, 1.0 + (next_turn_deg_ - turns_->mean_deg()) / gain));
}

void ForagingNetwork::CountFruitlessTurns() {
  bool attracted = false;
  for (int x = 0; x < 3; ++x) attracted = attracted || tick_counts_[iv_[x]] > 0;
  if (attracted || tick_counts_[f_] > 0) {
    fruitless_turns_ = 0;
  } else if (tick_counts_[k_] > 0) {
    ++fruitless_turns_;  // a rotation begins
  }
  // Once the last of them has ended (S silent), E fires in the next control period.
  escape_now_ =
      fruitless_turns_ >= p_.escape_after_turns && tick_counts_[k_] == 0 && tick_counts_[s_] == 0;
  if (escape_now_) fruitless_turns_ = 0;
}

std::array<double, 2> ForagingNetwork::Step(const NetworkInputs& in) {
  const stats::ScopedStage timed(stats::Stage::kNetwork);
  if (in.vision.size() != v_.size() || in.target.size() != v_.size()) {
    throw std::invalid_argument("network inputs for the wrong number of colours");
  }
  auto sensory = [&](double s) {
    return s > 0 ? p_.sensory_onset + p_.proximity_gain * std::min(s, 1.0) : 0.0;
  };
  for (int x = 0; x < 3; ++x) {
    net_.set_external(c_[x], in.contact[x] > 0 ? p_.contact_current : 0.0);
    net_.set_external(d_[x], sensory(in.proximity[x]));
  }
  for (size_t c = 0; c < v_.size(); ++c) {
    net_.set_external(t_[c], in.target[c] > 0 ? p_.target_current : 0.0);
    for (int x = 0; x < 3; ++x) {
      net_.set_external(v_[c][x], vision_gain_ * std::clamp(in.vision[c][x], 0.0, 1.0));
    }
  }
  if (e_ >= 0) net_.set_external(e_, escape_now_ ? p_.target_current : 0.0);
  for (int i = 0; i < net_.size(); ++i) before_[i] = net_.count(i);
  net_.Run(p_.steps_per_tick, p_.dt_ms);
  for (int i = 0; i < net_.size(); ++i) tick_counts_[i] = net_.count(i) - before_[i];
  // K beat in this tick: its rotation has the angle drawn before; draw the next one's.
  if (turns_ && tick_counts_[k_] > 0) DrawNextTurn();
  if (e_ >= 0) CountFruitlessTurns();

  const double period_s = p_.steps_per_tick * p_.dt_ms / 1000.0;
  std::array<double, 2> wheels{};
  for (int side = 0; side < 2; ++side) {
    const double rate = tick_counts_[o_[side]] / period_s;
    wheels[side] = p_.wheel_gain * (rate - p_.measured_baseline_hz);
  }
  return wheels;
}

}  // namespace bioforage::agent
