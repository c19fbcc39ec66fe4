// The launcher's DDS observer: takes the run's acks, Rw, contacts (and, when it draws, the
// world's states) from the domain and follows them in a RunWatch (app/cli/run_watch.h), for the
// progress line and --view / --snapshot-every.
//
// Reads: bioforage_TargetState, bioforage_Reward, bioforage_TargetContact,
//        bioforage_WorldState (only with --view / --snapshot-every). Writes nothing.
#ifndef BIOFORAGE_CLI_LIVE_VIEW_H_
#define BIOFORAGE_CLI_LIVE_VIEW_H_

#include <chrono>
#include <memory>
#include <string>

#include "app/cli/run_watch.h"
#include "core/proto/config.pb.h"
#include "process/network_flags.h"

namespace bioforage::cli {

class Observer : public RunWatch {
 public:
  // `net`: --peers / --interface of the launcher (default: loopback). secure_dir: join with the
  // identity "observer" of that `bioforage certs` folder (DDS Security), or plain when empty.
  Observer(int domain, const config::Experiment& cfg, const ViewOptions& view,
           const std::string& out, const NetworkFlags& net = {},
           const std::string& secure_dir = "");
  ~Observer() override;
  // Takes what arrived, waiting up to `timeout` for something.
  void Poll(std::chrono::milliseconds timeout);

 private:
  struct Dds;
  std::unique_ptr<Dds> dds_;
};

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_LIVE_VIEW_H_
