// The spiking network allocates nothing while it runs: its Eigen buffers are sized when the
// network is built. This binary counts every malloc / calloc / realloc
// (tests/util/count_allocations.h).
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "agent/network.h"
#include "tests/util/count_allocations.h"

namespace {
void* volatile sink = nullptr;
}  // namespace

namespace bioforage::agent {
namespace {

using testing::Allocations;

TEST(NetworkAllocationTest, TheCounterSeesAllocations) {
  const long before = Allocations();
  std::vector<double> v(100);
  sink = v.data();
  EXPECT_EQ(Allocations() - before, 1);
}

TEST(NetworkAllocationTest, RunAllocatesNothing) {
  SpikingNetwork net;
  const int pre = net.AddNeuron("pre", 30.0);
  const int post = net.AddNeuron("post", 10.0);
  net.AddSynapse(pre, post, 20.0, 20.0);
  net.AddSynapse(post, pre, -5.0, 50.0, 0.3);
  net.set_noise(2.0, 7);
  net.set_noisy(pre, true);
  net.Run(1, 1.0);  // builds W for this dt
  const long before = Allocations();
  net.Run(1000, 1.0);
  EXPECT_EQ(Allocations() - before, 0);
  EXPECT_GT(net.count(pre), 0u);
}

TEST(NetworkAllocationTest, ForagingStepAllocatesNothing) {
  ForagingParams p;  // uncalibrated weights do: only the allocations are counted
  ForagingNetwork net({'B', 'Y'}, p);
  net.net().set_noise(3.0, 42);
  NetworkInputs in;
  in.vision = {{0.0, 1.0, 0.0}, {0.5, 0.0, 0.0}};
  in.target = {0.0, 1.0};
  in.proximity = {0.3, 0.0, 0.0};
  in.contact = {0.0, 0.0, 1.0};
  net.Step(in);
  const long before = Allocations();
  for (int i = 0; i < 100; ++i) net.Step(in);
  EXPECT_EQ(Allocations() - before, 0);
}

}  // namespace
}  // namespace bioforage::agent
