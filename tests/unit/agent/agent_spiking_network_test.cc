// SpikingNetwork (Eigen vectors and a sparse weight matrix) against a plain synapse-by-synapse
// loop over IzhikevichNeuron: the same numbers, bit for bit, at every step. This is the
// determinism contract: a run's events do not depend on how the network is vectorised.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "agent/izhikevich.h"
#include "agent/network.h"

namespace bioforage::agent {
namespace {

// The reference: the network's definition written as the obvious loops.
struct ReferenceNetwork {
  struct Synapse {
    int pre, post;
    double weight, tau_ms, jump, x;
  };
  std::vector<IzhikevichNeuron> neurons;
  std::vector<double> bias, external, input;
  std::vector<int> counts;
  std::vector<Synapse> synapses;
  double floor = -40.0;

  void AddNeuron(double b) {
    neurons.emplace_back();
    bias.push_back(b);
    external.push_back(0.0);
    input.push_back(0.0);
    counts.push_back(0);
  }
  void Step(double dt) {
    const size_t n = neurons.size();
    for (size_t i = 0; i < n; ++i) input[i] = bias[i] + external[i];
    for (const Synapse& s : synapses) input[s.post] += s.weight * s.x;
    for (size_t i = 0; i < n; ++i) input[i] = std::max(input[i], floor);
    std::vector<bool> fired(n);
    for (size_t i = 0; i < n; ++i) {
      fired[i] = neurons[i].Step(input[i], dt);
      counts[i] += fired[i];
    }
    for (Synapse& s : synapses) {
      s.x *= std::exp(-dt / s.tau_ms);
      if (fired[s.pre]) s.x += s.jump * (1.0 - s.x);
    }
  }
};

// Four neurons and synapses added in an order that makes some share a gate and forces others
// onto a new one (0 -> 3 after 1 -> 3; the second 0 -> 2), with inhibition down to the input
// floor; the same network into `ref` if given.
void BuildExample(SpikingNetwork* net, ReferenceNetwork* ref) {
  for (double b : {30.0, 45.0, 10.0, 24.0}) {
    net->AddNeuron("n", b);
    if (ref) ref->AddNeuron(b);
  }
  const std::vector<ReferenceNetwork::Synapse> synapses = {
      {0, 2, 30.0, 20.0, 1.0, 0}, {1, 3, -10.0, 50.0, 1.0, 0}, {1, 2, 15.0, 50.0, 1.0, 0},
      {0, 3, 12.0, 20.0, 1.0, 0}, {0, 2, 5.0, 20.0, 1.0, 0},   {2, 0, 8.0, 10.0, 0.3, 0},
      {3, 1, -90.0, 30.0, 1.0, 0}};
  for (const auto& s : synapses) {
    net->AddSynapse(s.pre, s.post, s.weight, s.tau_ms, s.jump);
    if (ref) ref->synapses.push_back(s);
  }
}

TEST(SpikingNetworkTest, MatchesTheSynapseBySynapseLoopExactly) {
  SpikingNetwork net;
  ReferenceNetwork ref;
  BuildExample(&net, &ref);
  EXPECT_EQ(net.gates(), 5);  // (0, 20), (1, 50), (0, 20) again, (2, 10, 0.3), (3, 30)
  for (int step = 0; step < 3000; ++step) {
    if (step == 1000) {
      net.set_external(2, 40.0);
      ref.external[2] = 40.0;
    }
    net.Run(1, 1.0);
    ref.Step(1.0);
    for (int i = 0; i < net.size(); ++i) {
      ASSERT_EQ(net.last_input(i), ref.input[i]) << "neuron " << i << " step " << step;
      ASSERT_EQ(net.v(i), ref.neurons[i].v()) << "neuron " << i << " step " << step;
      ASSERT_EQ(net.u(i), ref.neurons[i].u()) << "neuron " << i << " step " << step;
      ASSERT_EQ(net.count(i), static_cast<uint32_t>(ref.counts[i])) << "neuron " << i;
    }
  }
  for (int i = 0; i < net.size(); ++i) EXPECT_GT(net.count(i), 0u) << "neuron " << i;
}

TEST(SpikingNetworkTest, ResetReturnsToRest) {
  SpikingNetwork net;
  BuildExample(&net, nullptr);
  net.Run(300, 1.0);
  ASSERT_GT(net.count(2), 0u);
  net.Reset();
  for (int i = 0; i < net.size(); ++i) {
    EXPECT_EQ(net.count(i), 0u);
    EXPECT_EQ(net.v(i), RestingPotential({}));
  }
  // Synapses closed: the first input is the bias alone.
  net.Run(1, 1.0);
  EXPECT_EQ(net.last_input(2), 10.0);
}

}  // namespace
}  // namespace bioforage::agent
