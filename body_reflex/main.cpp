// body_reflex: the attitude reflexes as a DDS process. It reads body/state (attitude and the feet's forces
// for the stance gate) and publishes one reflex command per leg on reflex/<L>, computed from the body state
// of tick n and used by the legs at tick n + 1.
#include <CLI/CLI.hpp>

#include <array>
#include <iostream>
#include <memory>
#include <mutex>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "body_reflex/attitude_reflex.hpp"
#include "common/cli.hpp"
#include "common/dds.hpp"
#include "common/legs.hpp"
#include "common/process.hpp"
#include "common/run_params.hpp"

namespace neuroloco {
namespace {

using namespace std::chrono_literals;

class ReflexProcess {
 public:
  explicit ReflexProcess(int domain)
      : node_("body_reflex", domain),
        control_(node_.reader(node_.topic<msg::RunControlPubSubType>(dds::kControlTopic), dds::Role::kControl)),
        body_(node_.reader(node_.topic<msg::BodyStatePubSubType>(dds::kBodyStateTopic), dds::Role::kTick)),
        alive_(node_.writer(node_.topic<msg::AliveTokenPubSubType>(dds::kReflexAliveTopic), dds::Role::kAlive)),
        status_(node_, "body_reflex") {
    for (int i = 0; i < kLegCount; ++i)
      reflex_[static_cast<std::size_t>(i)] =
          node_.writer(node_.topic<msg::ReflexCommandPubSubType>(dds::reflex_topic(i)), dds::Role::kTick);
    dds::attach_data_available(ws_, control_);
    on_body_.listen(body_);  // answered on the thread that received it (docs/performance.md)
  }

  int run() {
    status_.publish(msg::STATUS_STARTING, 0);
    auto last_assert = std::chrono::steady_clock::now();
    bool ready = false;
    while (!stop_requested() && !finished_) {
      dds::wait_for_data(ws_, dds::kLivelinessAssertPeriod / 2);
      const auto now = std::chrono::steady_clock::now();
      if (now - last_assert >= dds::kLivelinessAssertPeriod) {
        alive_->assert_liveliness();  // alive for the simulator and the legs while this thread runs
        last_assert = now;
      }
      if (!ready && run_ == 0 && dds::matched_writers(body_) > 0 && all_reflexes_matched()) {
        ready = true;
        status_.publish(msg::STATUS_READY, 0);
      }
      take_control();
    }
    on_body_.close();  // the reader's thread touches nothing more
    if (run_ == 0) {  // stopped before a run: what it had matched, for the run's log
      std::cerr << "body_reflex: stopped before a run: at its end its liveliness writer matched " << dds::matched_readers(alive_)
                << " reader(s), its reflex writers";
      for (std::size_t l = 0; l < reflex_.size(); ++l)
        std::cerr << " " << kLegNames[l] << " " << dds::matched_readers(reflex_[l]);
      std::cerr << "\n";
    }
    if (!failed_) status_.publish(msg::STATUS_STOPPED, run_);  // a FAILED status stays the last word
    if (!failed_) dds::linger_until_unmatched(control_, dds::kLingerAfterStop);  // the orchestrator leaves first
    return failed_ ? 1 : 0;
  }

 private:
  bool all_reflexes_matched() const {
    for (auto* w : reflex_)
      if (dds::matched_readers(w) == 0) return false;
    return true;
  }

  void take_control() {
    msg::RunControl c;
    while (dds::take_one(control_, c)) {
      if (c.command() == msg::CONTROL_START && run_ == 0) {  // only while idle
        try {
          const YAML::Node root = YAML::Load(c.scenario());
          const ReflexParams p = reflex_param_table().load(root["reflex"], "run/control");
          const RunParams run = load_run_params(root, "run/control");
          auto net = std::make_unique<AttitudeReflex>(p, 1.0 / run.control_rate);
          {
            std::lock_guard<std::mutex> lock(mutex_);
            reflex_net_ = std::move(net);
            ticks_ = run.ticks();
            run_ = c.run();
          }
          status_.publish(msg::STATUS_RUNNING, run_);
        } catch (const std::exception& e) {
          std::cerr << "body_reflex: " << e.what() << "\n";
          status_.publish(msg::STATUS_FAILED, c.run(), e.what());
          failed_ = finished_ = true;
        }
      } else if (c.command() == msg::CONTROL_STOP && c.run() == run_ && run_ != 0) {
        finished_ = true;
      }
    }
  }

  // On the thread that received body states (Fast DDS holds the reader's lock): taken from this reader only,
  // answered under our lock, written once it is released. The main thread never holds our lock while it calls
  // into Fast DDS.
  void on_body() {
    std::vector<msg::BodyState> got;
    msg::BodyState b;
    while (dds::take_one(body_, b)) got.push_back(b);
    std::vector<std::array<msg::ReflexCommand, kLegCount>> out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& s : got)
        if (s.run() == run_ && reflex_net_ && s.tick() < ticks_ && answer(s))  // not another run's, nor beyond its end
          out.push_back(last_);
    }
    for (auto& r : out)
      for (std::size_t i = 0; i < kLegCount; ++i) reflex_[i]->write(&r[i]);
  }

  // A body state of a tick already answered is the simulator sending it again (for a leg waiting on this
  // process after a restart): the same reflexes are sent again; the network does not step twice. Returns true
  // if last_ is to be sent.
  bool answer(const msg::BodyState& b) {
    if (answered_ && b.tick() <= last_[0].tick()) return b.tick() == last_[0].tick();
    ReflexInput in;
    in.roll = b.roll();
    in.pitch = b.pitch();
    for (std::size_t i = 0; i < 4; ++i) in.grf[i] = b.grf()[i];
    const auto out = reflex_net_->step(in);
    for (std::size_t i = 0; i < 4; ++i) {
      msg::ReflexCommand r;
      r.run(run_);
      r.tick(b.tick());
      r.t(b.t());
      r.hip2(out[i].hip2);
      r.knee(out[i].knee);
      last_[i] = r;
    }
    answered_ = true;
    return true;
  }

  // Shared with the reader's thread, under mutex_. The callback is declared before node_, which it touches until
  // closed.
  std::mutex mutex_;
  dds::DataCallback on_body_{[this](dds::fdds::DataReader*) { on_body(); }};

  dds::Node node_;
  dds::fdds::DataReader* control_;
  dds::fdds::DataReader* body_;
  dds::fdds::DataWriter* alive_;
  std::array<dds::fdds::DataWriter*, kLegCount> reflex_{};
  dds::StatusPublisher status_;
  dds::fdds::WaitSet ws_;
  std::uint64_t run_ = 0;
  long ticks_ = 0;  // the run's control ticks
  bool finished_ = false, failed_ = false;
  std::unique_ptr<AttitudeReflex> reflex_net_;
  std::array<msg::ReflexCommand, kLegCount> last_{};  // the reflexes of the last tick answered
  bool answered_ = false;
};

}  // namespace
}  // namespace neuroloco

int main(int argc, char** argv) {
  CLI::App app{
      "The attitude reflexes (paper section III.C) as a DDS process: reads body/state, publishes reflex/<L>\n"
      "for each leg. Parameters come from the scenario the orchestrator publishes on run/control."};
  int domain = -1;
  app.add_option("--domain", domain, "DDS domain id (default: $NEUROLOCO_DOMAIN or 0)")->check(CLI::Range(0, 232));
  if (const auto rc = neuroloco::parse_command_line(app, argc, argv)) return *rc;
  neuroloco::install_stop_handlers();
  try {
    neuroloco::ReflexProcess p(domain >= 0 ? domain : neuroloco::dds::default_domain());
    return p.run();
  } catch (const std::exception& e) {
    std::cerr << "body_reflex: " << e.what() << "\n";
    return 1;
  }
}
