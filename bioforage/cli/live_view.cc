#include "bioforage/cli/live_view.h"

#include <bioforage.h>

#include <cstdio>
#include <filesystem>
#include <map>

#include "bioforage/colours.h"
#include "bioforage/dds.h"
#include "bioforage/topics.h"

namespace bioforage::cli {

struct Observer::Impl {
  Impl(int domain, const config::Experiment& c, const Flags& flags, const std::string& out_dir)
      : cfg(c),
        participant(domain),
        target_topic(participant, &bioforage_msg_TargetState_desc, topics::kTargetState),
        reward_topic(participant, &bioforage_msg_Reward_desc, topics::kReward),
        contact_topic(participant, &bioforage_msg_TargetContact_desc, topics::kTargetContact),
        targets(participant, target_topic, topics::LockstepQos()),
        rewards(participant, reward_topic, topics::RewardQos()),
        contacts(participant, contact_topic, topics::EventQos()),
        waitset(participant),
        out(out_dir) {
    waitset.Attach(targets);
    waitset.Attach(rewards);
    waitset.Attach(contacts);
    (void)flags;
  }

  void Poll(std::chrono::milliseconds timeout) {
    waitset.Wait(timeout);
    targets.TakeAll([&](const bioforage_msg_TargetState* t, const dds_sample_info_t&) {
      if (t != nullptr && t->tick > tick) tick = t->tick;
    });
    rewards.TakeAll([&](const bioforage_msg_Reward* r, const dds_sample_info_t&) {
      if (r == nullptr || r->cycle <= cycle) return;
      cycle = r->cycle;
      last_rw_time = r->rw_time;
      last_cycle_takers = current_takers;
      current_takers.clear();
    });
    contacts.TakeAll([&](const bioforage_msg_TargetContact* c, const dds_sample_info_t&) {
      if (c == nullptr || c->colour <= 0) return;
      // Only the first robot on the target retrieves it; later ones in the same tick do not.
      if (c->tick == last_contact_tick) return;
      last_contact_tick = c->tick;
      if (!current_takers.empty()) current_takers += " ";
      current_takers += std::string(1, Letter(c->colour)) + ":R" + std::to_string(c->robot_id);
    });
  }

  config::Experiment cfg;
  dds::Participant participant;
  dds::Topic<bioforage_msg_TargetState> target_topic;
  dds::Topic<bioforage_msg_Reward> reward_topic;
  dds::Topic<bioforage_msg_TargetContact> contact_topic;
  dds::Reader<bioforage_msg_TargetState> targets;
  dds::Reader<bioforage_msg_Reward> rewards;
  dds::Reader<bioforage_msg_TargetContact> contacts;
  dds::WaitSet waitset;
  std::string out;
  int cycle = 0;
  long long tick = 0;
  double last_rw_time = 0.0;
  long long last_contact_tick = -1;
  std::string current_takers;
  std::string last_cycle_takers;
};

Observer::Observer(int domain, const config::Experiment& cfg, const Flags& flags,
                   const std::string& out)
    : impl_(std::make_unique<Impl>(domain, cfg, flags, out)) {}
Observer::~Observer() = default;
void Observer::Poll(std::chrono::milliseconds timeout) { impl_->Poll(timeout); }
int Observer::cycle() const { return impl_->cycle; }
long long Observer::tick() const { return impl_->tick; }
double Observer::last_rw_time() const { return impl_->last_rw_time; }
std::string Observer::last_takers() const {
  return impl_->current_takers.empty() ? impl_->last_cycle_takers : impl_->current_takers;
}

}  // namespace bioforage::cli
