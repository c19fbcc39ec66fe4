// SpikingNetwork (agent/network.h): the population of Izhikevich neurons and their synapses.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agent/network.h"

namespace bioforage::agent {

SpikingNetwork::SpikingNetwork(const IzhikevichParams& params) : params_(params) {}

namespace {

// Appends one entry to an Eigen vector (while the network is built, not while it runs).
template <class Vector, class Value>
void Append(Vector& vector, Value value) {
  vector.conservativeResize(vector.size() + 1);
  vector[vector.size() - 1] = value;
}

}  // namespace

int SpikingNetwork::AddNeuron(std::string name, double bias) {
  const IzhikevichNeuron rest(params_);
  names_.push_back(std::move(name));
  Append(v_, rest.v());
  Append(u_, rest.u());
  Append(bias_, bias);
  Append(external_, 0.0);
  Append(input_, 0.0);
  Append(counts_, 0.0);
  Append(noisy_, false);
  Append(fired_, 0.0);
  last_gate_.push_back(-1);
  return size() - 1;
}

int SpikingNetwork::AddSynapse(int pre, int post, double weight, double tau_ms, double jump) {
  if (pre < 0 || pre >= size() || post < 0 || post >= size()) {
    throw std::invalid_argument("synapse between unknown neurons");
  }
  if (!(tau_ms > 0) || !(jump > 0 && jump <= 1)) {
    throw std::invalid_argument("synapse needs tau_ms > 0 and jump in (0, 1]");
  }
  // Join a closed gate of the same kind if it comes after the post neuron's last synapse (so
  // that the column order of W keeps each neuron's synapses in the order they were added);
  // otherwise open a new gate.
  int gate = -1;
  for (int g = last_gate_[post] + 1; g < gates(); ++g) {
    if (gate_pre_[g] == pre && gate_tau_[g] == tau_ms && gate_jump_[g] == jump && x_[g] == 0.0) {
      gate = g;
      break;
    }
  }
  if (gate < 0) {
    gate = gates();
    gate_pre_.push_back(pre);
    gate_tau_.push_back(tau_ms);
    next_tau_.push_back(tau_ms);
    Append(gate_jump_, jump);
    Append(gate_decay_, 0.0);
    Append(next_decay_, 0.0);
    Append(x_, 0.0);
  }
  synapses_.push_back({pre, post, weight, tau_ms, jump});
  synapse_gate_.push_back(gate);
  last_gate_[post] = gate;
  built_dt_ = -1.0;  // rebuild W and the decay factors
  return gate;
}

void SpikingNetwork::RetimeGate(int gate, double tau_ms) {
  if (gate < 0 || gate >= gates() || !(tau_ms > 0)) {
    throw std::invalid_argument("retiming needs a gate and tau_ms > 0");
  }
  next_tau_[gate] = tau_ms;
  if (built_dt_ > 0) next_decay_[gate] = std::exp(-built_dt_ / tau_ms);
  retimed_ = true;
}

void SpikingNetwork::Build(double dt_ms) {
  for (int g = 0; g < gates(); ++g) {
    gate_decay_[g] = std::exp(-dt_ms / gate_tau_[g]);
    next_decay_[g] = std::exp(-dt_ms / next_tau_[g]);
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(synapses_.size());
  for (size_t s = 0; s < synapses_.size(); ++s) {
    entries.emplace_back(synapses_[s].post, synapse_gate_[s], synapses_[s].weight);
  }
  w_.resize(size(), gates());
  w_.setFromTriplets(entries.begin(), entries.end());
  w_.makeCompressed();
  built_dt_ = dt_ms;
}

void SpikingNetwork::set_noise(double stddev, uint64_t seed) {
  noise_ = stddev;
  rng_.Seed(seed);  // portable: the same numbers on every platform
}

int SpikingNetwork::Find(const std::string& name) const {
  for (int i = 0; i < size(); ++i) {
    if (names_[i] == name) return i;
  }
  return -1;
}

void SpikingNetwork::ClearCounts() { counts_.setZero(); }

void SpikingNetwork::Reset() {
  const IzhikevichNeuron rest(params_);
  v_.setConstant(rest.v());
  u_.setConstant(rest.u());
  x_.setZero();
  fired_.setZero();
  ClearCounts();
}

void SpikingNetwork::Run(int steps, double dt_ms) {
  if (built_dt_ != dt_ms) Build(dt_ms);
  // One pass per stage over plain arrays: the operations of the population form (Eigen's
  // element-wise expressions and its column-major sparse product, which adds w * x column by
  // column into the input) in the same order, so the same numbers, at a third of the cost of
  // the expression-per-stage form (bench_micro BM_AgentNetworkStep).
  const int n = size();
  const int gates = this->gates();
  double* v = v_.data();
  double* u = u_.data();
  double* in = input_.data();
  double* fired = fired_.data();
  double* counts = counts_.data();
  double* x = x_.data();
  const double* bias = bias_.data();
  const double* external = external_.data();
  double* decay = gate_decay_.data();
  const double* next_decay = next_decay_.data();
  const double* jump = gate_jump_.data();
  const int* outer = w_.outerIndexPtr();
  const int* row = w_.innerIndexPtr();
  const double* weight = w_.valuePtr();
  const IzhikevichParams& p = params_;
  for (int step = 0; step < steps; ++step) {
    // 1. Input currents from the synapses' state at the start of the step.
    for (int i = 0; i < n; ++i) in[i] = bias[i] + external[i];
    for (int g = 0; g < gates; ++g) {
      const double xg = x[g];
      for (int k = outer[g]; k < outer[g + 1]; ++k) in[row[k]] += weight[k] * xg;
    }
    if (noise_ > 0) {
      for (int i = 0; i < n; ++i) {
        if (noisy_[i]) in[i] += noise_ * rng_.Gaussian();
      }
    }
    // 2. Every neuron advances by dt (eqs. 1 and 2); a spike resets it (v <- c, u <- u + d).
    for (int i = 0; i < n; ++i) {
      in[i] = std::max(in[i], floor_);
      double vi = v[i], ui = u[i];
      IntegrateSubthreshold(vi, ui, in[i], dt_ms, p);
      const bool spiked = vi >= p.v_peak;
      if (spiked) {
        vi = p.c;
        ui += p.d;
        counts[i] += 1.0;
      }
      fired[i] = spiked ? 1.0 : 0.0;
      v[i] = vi;
      u[i] = ui;
    }
    // 3. Synapses close with their time constant and open on a presynaptic spike.
    // A retimed gate (RetimeGate) takes its next time constant when it opens.
    for (int g = 0; g < gates; ++g) {
      const bool open = fired[gate_pre_[g]] != 0.0;
      if (open && retimed_) decay[g] = next_decay[g];
      x[g] *= decay[g];
      if (open) x[g] += jump[g] * (1.0 - x[g]);
    }
  }
}

}  // namespace bioforage::agent
