#include "app/cli/live_view.h"

#include <vector>

#include "transport/convert.h"
#include "transport/dds.h"
#include "transport/topics.h"

namespace bioforage::cli {

struct Observer::Dds {
  Dds(int domain, const NetworkFlags& net, const std::string& secure_dir, bool states_wanted)
      : participant(domain, dds::OnNetwork(net.resolved, {secure_dir, "observer"})),
        targets(participant),
        rewards(participant),
        contacts(participant),
        waitset(participant) {
    waitset.Attach(targets);
    waitset.Attach(rewards);
    waitset.Attach(contacts);
    if (states_wanted) {
      states = std::make_unique<topics::Subscription<topics::WorldStateTopic>>(participant);
      waitset.Attach(*states);
    }
  }

  dds::Participant participant;
  topics::Subscription<topics::TargetStateTopic> targets;
  topics::Subscription<topics::RewardTopic> rewards;
  topics::Subscription<topics::TargetContactTopic> contacts;
  std::unique_ptr<topics::Subscription<topics::WorldStateTopic>> states;
  dds::WaitSet waitset;
  WorldStateMsg state;  // kept: each taken state converted into it
  std::vector<TargetContactMsg> fresh_contacts;
  std::vector<TargetStateMsg> fresh_acks;
  std::vector<RewardMsg> fresh_rewards;
};

Observer::Observer(int domain, const config::Experiment& cfg, const ViewOptions& view,
                   const std::string& out, const NetworkFlags& net, const std::string& secure_dir)
    : RunWatch(cfg, view, out),
      dds_(std::make_unique<Dds>(domain, net, secure_dir, wants_states())) {}

Observer::~Observer() = default;

void Observer::Poll(std::chrono::milliseconds timeout) {
  Dds& d = *dds_;
  d.waitset.Wait(timeout);
  if (d.states) {
    d.states->TakeAll([&](const bioforage_msg_WorldState* s, const dds::SampleInfo&) {
      if (s == nullptr) return;
      convert::FromSample(*s, &d.state);
      OnState(d.state);
    });
  }
  d.fresh_contacts.clear();
  d.fresh_acks.clear();
  d.fresh_rewards.clear();
  d.contacts.TakeAll([&](const bioforage_msg_TargetContact* c, const dds::SampleInfo&) {
    if (c != nullptr) d.fresh_contacts.push_back(convert::FromSample(*c));
  });
  d.targets.TakeAll([&](const bioforage_msg_TargetState* t, const dds::SampleInfo&) {
    if (t != nullptr) d.fresh_acks.push_back(convert::FromSample(*t));
  });
  d.rewards.TakeAll([&](const bioforage_msg_Reward* r, const dds::SampleInfo&) {
    if (r != nullptr) d.fresh_rewards.push_back(convert::FromSample(*r));
  });
  OnEvents(d.fresh_contacts, d.fresh_acks, d.fresh_rewards);
}

}  // namespace bioforage::cli
