// The spiking network of the paper's Fig. 1: a generic network of Izhikevich neurons with
// conductance-like synapses (SpikingNetwork), and the foraging controller built from it
// (ForagingNetwork): input neurons C_x, D_x and, per target colour, one Sensing and
// Specialization Module (S&SM) with its vision neurons V_x and target neuron T; inter neurons
// IO_x, IV_x and the search pair K, S; output neurons O_L, O_R, whose spike rates drive the
// wheels. Synapses are fixed. See docs/model.md for every weight and why.
#ifndef BIOFORAGE_AGENT_NETWORK_H_
#define BIOFORAGE_AGENT_NETWORK_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agent/izhikevich.h"
#include "agent/search_turns.h"
#include "core/util/random.h"

namespace bioforage::agent {

// A network of identical Izhikevich neurons. Synapse s from neuron pre to neuron post has a
// gating variable x_s in [0, 1]: a spike of pre sets x_s <- x_s + jump (1 - x_s), and x_s decays
// with time constant tau between spikes; it injects weight * x_s into post. jump = 1 makes a
// synapse that one spike opens fully (its current saturates at `weight` for fast firing);
// a small jump makes one that integrates the presynaptic rate.
//
// The state is held as Eigen vectors, one entry per neuron (v, u, bias, external and total
// input), and stepped with whole-vector operations. Synapses with the same presynaptic neuron,
// tau and jump share one gating variable (they open and close together): the gates form the
// vector x, and the weights a sparse matrix W (neurons x gates), so the synaptic input is W x.
// W is column-major and its columns are ordered so that each neuron sums its synapses in the
// order they were added: the floating-point sums are those of a synapse-by-synapse loop.
// Nothing is allocated while running (the buffers are sized when the network is built).
class SpikingNetwork {
 public:
  explicit SpikingNetwork(const IzhikevichParams& params = {});

  // A neuron with a constant bias current; returns its index.
  int AddNeuron(std::string name, double bias = 0.0);
  // Returns the synapse's gate (see gates()).
  int AddSynapse(int pre, int post, double weight, double tau_ms, double jump = 1.0);
  // From the gate's next opening on (a spike of its presynaptic neuron), it closes with time
  // constant tau_ms instead of its own; the opening in progress keeps the time constant it
  // opened with. Every synapse of the gate follows. Retiming one opening at a time is how each
  // search rotation gets its own length (ForagingNetwork::SetSearchTurns).
  void RetimeGate(int gate, double tau_ms);

  // External (sensory) input current of a neuron, held until changed.
  void set_external(int neuron, double current) { external_[neuron] = current; }
  double external(int neuron) const { return external_[neuron]; }
  void set_bias(int neuron, double bias) { bias_[neuron] = bias; }
  double bias(int neuron) const { return bias_[neuron]; }
  // Gaussian noise of this standard deviation is added to the input of the neurons marked
  // noisy, drawn afresh at every neuron step from `rng` (none when stddev is 0).
  void set_noise(double stddev, uint64_t seed);
  void set_noisy(int neuron, bool noisy) { noisy_[neuron] = noisy; }
  // The total input of a neuron is kept >= floor: inhibition saturates there (as it would at
  // an inhibitory reversal potential). This also keeps v above about -105 mV, where the
  // half-step Euler scheme of eq. (1) is stable (below -112.5 mV a half step of 0.5 ms
  // overshoots: |0.5 * dF/dv| = |0.5 * (0.08 v + 5)| > 2).
  void set_input_floor(double floor) { floor_ = floor; }

  // Advances `steps` steps of dt_ms; spikes are added to the counters.
  void Run(int steps, double dt_ms);

  int size() const { return static_cast<int>(names_.size()); }
  const std::string& name(int neuron) const { return names_[neuron]; }
  int Find(const std::string& name) const;  // -1 if none
  // Spikes since the last ClearCounts.
  uint32_t count(int neuron) const { return static_cast<uint32_t>(counts_[neuron]); }
  void ClearCounts();
  // The input current a neuron received at the last step (bias + external + synapses).
  double last_input(int neuron) const { return input_[neuron]; }
  // Membrane potential (mV) and recovery variable of a neuron.
  double v(int neuron) const { return v_[neuron]; }
  double u(int neuron) const { return u_[neuron]; }
  // Number of gating variables (synapse columns of W); at most the number of synapses.
  int gates() const { return static_cast<int>(gate_pre_.size()); }

  // Back to rest: neurons at their resting state, synapses closed, counters zero.
  void Reset();

 private:
  struct Synapse {
    int pre;
    int post;
    double weight;
    double tau_ms;
    double jump;
  };
  // Builds W and the gate decays from synapses_ (after AddSynapse), for this dt.
  void Build(double dt_ms);

  IzhikevichParams params_;
  std::vector<std::string> names_;
  Eigen::ArrayXd v_, u_;
  Eigen::ArrayXd bias_;
  Eigen::ArrayXd external_;
  Eigen::VectorXd input_;
  Eigen::ArrayXd counts_;  // whole numbers (exact in a double up to 2^53)
  Eigen::Array<bool, Eigen::Dynamic, 1> noisy_;
  Eigen::ArrayXd fired_;           // 1 if the neuron spiked at the last step, else 0
  std::vector<Synapse> synapses_;  // as added
  std::vector<int> synapse_gate_;  // gate of each synapse
  std::vector<int> last_gate_;     // per neuron: the gate of its last synapse, -1 if none
  // Gates: presynaptic neuron, tau, decay exp(-dt / tau) per step, jump, and state x in [0, 1].
  std::vector<int> gate_pre_;
  std::vector<double> gate_tau_;
  std::vector<double> next_tau_;  // tau of each gate's next opening (RetimeGate)
  Eigen::ArrayXd gate_decay_, gate_jump_;
  Eigen::ArrayXd next_decay_;  // exp(-dt / next_tau_)
  bool retimed_ = false;       // some gate was retimed: openings take next_decay_
  Eigen::VectorXd x_;
  Eigen::SparseMatrix<double, Eigen::ColMajor> w_;  // neurons x gates
  double built_dt_ = -1.0;                          // dt of W and the decays; -1: rebuild
  double floor_ = -40.0;
  double noise_ = 0.0;
  PortableRandom rng_;
};

// Sensory stimuli of one control period, as perception delivers them.
struct NetworkInputs {
  // Per S&SM (target colour, config order): visual stimulus on the left, centre and right
  // thirds of the image, each in [0, 1].
  std::vector<std::array<double, 3>> vision;
  // Per S&SM: 1 if the target sensor shows the colour under the robot.
  std::vector<double> target;
  std::array<double, 3> proximity{};  // D_x stimulus in [0, 1]: 0 far, 1 touching
  std::array<double, 3> contact{};    // C_x: 0 or 1
};

// Fixed parameters of the foraging network (weights in the unit of the input current I of
// eq. 1, time constants in ms). The defaults are the documented values of docs/model.md;
// the weights onto the output neurons and the search timing are derived from the config by
// ForagingNetwork (Calibrate).
struct ForagingParams {
  IzhikevichParams neuron;
  double dt_ms = 1.0;           // brain.neuron_dt_ms
  int steps_per_tick = 50;      // physics.control_period_s / neuron_dt_ms
  double i_ina = 14.0;          // brain.i_ina
  double vth_reference = 20.0;  // brain.vth_initial: the bias the read-out is calibrated at

  // Sensory transduction of the input neurons. D_x: I = onset + gain * s for a proximity
  // s > 0, else 0; C_x and T: a fixed current while touching / on the target, else 0.
  double sensory_onset = 24.0;  // just above the rheobase, so any stimulus makes spikes
  double proximity_gain = 30.0;
  double contact_current = 40.0;
  double target_current = 40.0;

  // Vision neurons: I = g_a V_th + vision_gain * s (s in [0, 1]). vision_gain is placed so that
  // a saturated stimulus makes the neuron fire exactly when g_a V_th > i_ina - vision_margin:
  // vision_gain = I* - i_ina + vision_margin, I* the saddle-node current.
  double vision_margin = 0.1;

  // Synapses: input layer -> inter layer.
  // V^c_x -> IV_x: tau bridges the gaps between the spikes of a vision neuron just above the
  // gate (6 Hz at g_a V_th = 14.6), so IV_x fires fast for any attractive threshold and the
  // approach speed does not depend on it (the paper's "fixed speed").
  double w_v_iv = 150.0, tau_v_iv = 200.0;
  double w_d_io = 80.0, tau_d_io = 20.0;          // D_x -> IO_x
  double w_c_io = 120.0, tau_c_io = 20.0;         // C_x -> IO_x
  double w_io_iv = -150.0, tau_io_iv = 50.0;      // IO_y -> IV_x (obstacles first)
  double w_ioc_ios = -400.0, tau_ioc_ios = 50.0;  // IO_C -> IO_L, IO_R (ahead first: backs off)

  // The search pair: the clock K fires once per search step; each K spike opens the K -> S
  // synapse, which holds S firing for the step's rotation.
  double search_pause_ms = 300.0;  // wanted stillness between two rotations, ms
  // After each rotation, a forward move of this length (m; 0: none, the robot stands still for
  // search_pause_ms) driven by the search-forward neuron F at search_forward_mps.
  double search_forward_m = 0.0;
  double f_bias = 100.0;  // F fires tonically unless inhibited (by S, IV_x, IO_x)
  double w_inhibit_f = -800.0, tau_s_f = 30.0, tau_inhibit_f = 150.0;
  // The leave move (retrieval.leave_m, 0.4 by default): after a retrieval of its own (a target
  // neuron T spikes), the robot drives forward about this far (m; 0: none) before it searches,
  // so that it is off the disc when it becomes active again. Each T opens a T -> F synapse
  // (w_t_f, tau_t_f derived) that holds F firing; F holds S (the search rotation) off meanwhile.
  // F is silent without it when search_forward_m is 0.
  double leave_m = 0.0;
  double w_t_f = 600.0, tau_t_f = 0.0;
  double leave_delay_ms = 600.0;  // IV_x's inhibition of F after the target vanished, about
  // The escape (retrieval.escape_after_turns, beyond the paper; 0: none): after this many search
  // rotations in a row in which nothing attracted the robot (no IV_x spike) and it did not move
  // forward, the escape neuron E fires for one control period once the rotation has ended, and
  // its E -> F synapse (w_t_f, tau_e_f derived) holds F firing, as a retrieval's T does for the
  // leave move: the robot drives about escape_m forward (obstacles and targets stop it) and then
  // searches again. Not calibrated: set from the config on the calibrated parameters.
  int escape_after_turns = 0;
  double escape_m = 0.0;  // the escape's length, m; calibrated with it (CalibrationKey)
  double tau_e_f = 0.0;   // derived when escape_m > 0
  bool f_tonic = false;   // F fires tonically even without search_forward_m (calibration)
  double k_bias = 0.0;    // derived: K's period = rotation + pause
  // S sits far below its rheobase and K's synapse far above it, so that the decaying K -> S
  // current crosses S's firing range quickly: S fires fast for tau ln(w / (I* - s_bias)) and
  // then stops, which makes the rotation start and stop sharply.
  double w_k_s = 600.0;
  double tau_k_s = 500.0;  // derived from brain.search_turn_deg
  // Derived: d(rotation, deg) / d(tau / tau_k_s) about tau_k_s, for rotations of their own
  // angle (ForagingNetwork::SetSearchTurns); 0: not measured (taken as search_turn_deg).
  double search_turn_gain_deg = 0.0;
  double s_bias = -200.0;                              // S is silent without K
  double w_iv_search = -800.0, tau_iv_search = 150.0;  // IV_x -> S: a target stops the search
  double w_io_search = -800.0, tau_io_search = 150.0;  // IO_x -> S: so does an obstacle
  // While S turns the robot on the spot, distances do not interrupt it (turning on the spot
  // does not approach anything); a contact still does: D_x alone cannot drive IO_x through
  // this inhibition, D_x and C_x together can.
  double w_s_io = -120.0, tau_s_io = 500.0;  // S -> IO_x, lasting over the pauses
  double input_floor = -40.0;                // see SpikingNetwork::set_input_floor
  double warmup_ms = 500.0;                  // settled with no input before the first tick

  // Output neurons: O_x fire at about baseline_hz with only their bias; the wheel speed of
  // side x is wheel_gain * (rate(O_x) - measured_baseline_hz), rate(O_x) = spikes in the
  // control period / its length. The weights below are derived.
  double baseline_hz = 200.0;         // wanted baseline rate of O_x, Hz
  double o_bias = 0.0;                // derived
  double measured_baseline_hz = 0.0;  // derived: the long-run rate of O_x at o_bias
  double wheel_gain = 0.002;          // m/s per Hz
  double tau_to_o = 30.0;             // synapses onto O_x from IV_x, S and F
  double tau_io_o = 300.0;            // from IO_x: an avoidance lasts a while after the obstacle
  // Wheel speeds (m/s) each driver asks for when it fires alone; weights onto O_L, O_R derived.
  std::array<double, 2> speed_iv_c{0.25, 0.25};    // target ahead: forward
  std::array<double, 2> speed_iv_l{-0.15, 0.15};   // target left: turn left (counter-clockwise)
  std::array<double, 2> speed_iv_r{0.15, -0.15};   // target right: turn right
  std::array<double, 2> speed_s{0.15, -0.15};      // search: clockwise on the spot
  std::array<double, 2> speed_io_l{0.3, 0.0};      // obstacle left: veer right, away from it
  std::array<double, 2> speed_io_r{0.0, 0.3};      // obstacle right: veer left
  std::array<double, 2> speed_io_c{-0.05, -0.25};  // obstacle ahead: back off turning right
  std::array<double, 2> speed_f{0.25, 0.25};       // search forward move
  // Derived weights [O_L, O_R] for each driver.
  std::array<double, 2> w_iv_c{}, w_iv_l{}, w_iv_r{}, w_s{}, w_io_l{}, w_io_r{}, w_io_c{}, w_f{};
};

class ForagingNetwork {
 public:
  // letters: the colour letter of each S&SM (names the neurons). params: with the derived
  // fields filled (see Calibrate).
  ForagingNetwork(const std::vector<char>& letters, const ForagingParams& params);

  // Derives the output weights, the read-out baseline and the search timing from the wanted
  // speeds (see docs/model.md). forward/turn in m/s, search_turn_deg in deg, wheel_base in m,
  // search_forward_m: the forward move after each search rotation (0: none).
  static ForagingParams Calibrate(ForagingParams p, double forward_mps, double turn_mps,
                                  double search_turn_deg, double wheel_base_m,
                                  double search_forward_m = 0.0);

  // The bias g_a V_th of each S&SM's vision neurons (the T_aN outputs).
  void SetThresholds(const std::vector<double>& g_a_vth);
  // Gives each search rotation from the next beat of K on its own angle A, drawn from `turns`
  // (whose mean is the calibrated search_turn_deg): the K -> S synapse of that beat closes with
  // tau_k_s (1 + (A - mean) / search_turn_gain_deg), so S fires, and the robot turns, for
  // that rotation. Without it every rotation is the calibrated one.
  void SetSearchTurns(const SearchTurnAngles& turns);
  // The angle (deg) the next search rotation was drawn to have; 0 without SetSearchTurns.
  double next_search_turn_deg() const { return next_turn_deg_; }
  // Runs one control period with these inputs; returns the wheel speeds {left, right}, m/s.
  std::array<double, 2> Step(const NetworkInputs& in);

  // Spikes of the last control period.
  uint32_t last_tick_spikes(int neuron) const { return tick_counts_[neuron]; }
  // True if the S&SM's target neuron spiked in the last control period.
  bool target_spiked(int colour) const { return tick_counts_[t_[colour]] > 0; }

  SpikingNetwork& net() { return net_; }
  const SpikingNetwork& net() const { return net_; }
  const ForagingParams& params() const { return p_; }
  int colours() const { return static_cast<int>(v_.size()); }
  double vision_gain() const { return vision_gain_; }

  // Neuron indices.
  int v(int colour, int side) const { return v_[colour][side]; }
  int t(int colour) const { return t_[colour]; }
  int c(int side) const { return c_[side]; }
  int d(int side) const { return d_[side]; }
  int io(int side) const { return io_[side]; }
  int iv(int side) const { return iv_[side]; }
  int k() const { return k_; }
  int s() const { return s_; }
  // Search forward; -1 when search_forward_m and leave_m are 0 and there is no escape.
  int f() const { return f_; }
  int e() const { return e_; }  // the escape neuron; -1 without the escape
  // Search rotations since the robot last saw something attractive or moved forward (counted
  // only with the escape).
  int fruitless_turns() const { return fruitless_turns_; }
  int o(int side) const { return o_[side]; }  // 0 left, 1 right

 private:
  ForagingParams p_;
  SpikingNetwork net_;
  double vision_gain_;
  std::vector<std::array<int, 3>> v_;
  std::vector<int> t_;
  std::vector<double> vth_;
  std::array<int, 3> c_{}, d_{}, io_{}, iv_{};
  int k_ = -1, s_ = -1, f_ = -1, e_ = -1;
  int fruitless_turns_ = 0;
  bool escape_now_ = false;  // E is driven in the next control period
  std::array<int, 2> o_{};
  std::vector<uint32_t> tick_counts_;
  std::vector<uint32_t> before_;
  int k_s_gate_ = -1;  // the K -> S synapse's gate
  std::optional<SearchTurnAngles> turns_;
  double next_turn_deg_ = 0.0;
  void DrawNextTurn();
  void CountFruitlessTurns();
};

}  // namespace bioforage::agent

#endif  // BIOFORAGE_AGENT_NETWORK_H_
