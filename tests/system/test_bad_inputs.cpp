// Bad inputs to the executables (docs/bad_inputs.md): a bad command line is refused by every program with exit
// status 2 and a message naming the flag and the value, before anything starts; samples crafted on a run's topics
// that do not belong to it (another run's nonce, a tick ahead of or behind the tick being run) leave a lockstep
// run's telemetry equal to the in-process run's.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "common/dds.hpp"
#include "system_helpers.hpp"

using namespace neuroloco_test;
namespace ndds = neuroloco::dds;
namespace msg = neuroloco::msg;

namespace {

struct Refusal {
  std::vector<std::string> argv;
  std::vector<std::string> says;  // each must be in the output
};

void expect_refused(const Refusal& r) {
  std::string joined;
  for (const auto& a : r.argv) joined += a + " ";
  std::string out;
  EXPECT_EQ(run(r.argv, &out), 2) << joined << "\n" << out;
  for (const auto& s : r.says) EXPECT_NE(out.find(s), std::string::npos) << joined << ": no '" << s << "' in\n" << out;
}

}  // namespace

TEST(BadCommandLine, TheOrchestratorRefusesBadFlagsBeforeStartingAnything) {
  const std::string orch = kBin + "/orchestrator", flat = kSrc + "/scenarios/flat.yaml";
  const std::string dir = fresh_dir("badflags");
  for (const Refusal& r : std::vector<Refusal>{
           {{orch}, {"A subcommand is required"}},
           {{orch, "walk", flat}, {"unknown command 'walk'"}},
           {{orch, "run", flat, "--out", dir, "--bogus"}, {"--bogus"}},
           {{orch, "run", flat, "--out", dir, "--domain"}, {"--domain"}},
           {{orch, "run", flat, "--out", dir, "--domain", "999"}, {"--domain", "999", "0 to 232"}},
           {{orch, "run", flat, "--out", dir, "--domain", "abc"}, {"--domain", "abc"}},
           {{orch, "run", flat, "--out", dir, "--mode", "fast"}, {"--mode", "fast", "dds", "inprocess"}},
           {{orch, "run", flat, "--out", dir, "--timing", "slow"}, {"--timing", "slow"}},
           {{orch, "run", flat, "--out", dir, "--rt-priority", "100"}, {"--rt-priority", "100"}},
           {{orch, "run", "--out", dir}, {"scenario is required"}},
           {{orch, "run", kSrc + "/scenarios/no_such.yaml", "--out", dir},
            {"bad scenario", "no_such.yaml: no such scenario file"}},
           {{orch, "run", flat, "--out", dir, "--set", "controller.MI"}, {"--set controller.MI: expected KEY=VALUE"}},
           {{orch, "run", flat, "--out", dir, "--set", "nosuch.key=1"}, {"nosuch"}},
           {{orch, "run", flat, "--out", dir, "--mode", "inprocess", "--timing", "realtime"}, {"realtime", "--mode dds"}},
           {{orch, "report", "/nonexistent/run"}, {"/nonexistent/run"}},
           {{orch, "sweep", "/nonexistent/sweep.yaml", "--out", dir}, {"/nonexistent/sweep.yaml"}},
           {{orch, "sweep", kSrc + "/sweeps/flat_mi.yaml", "--out", dir, "--workers", "0"}, {"--workers", "0"}},
       })
    expect_refused(r);
  EXPECT_FALSE(fs::exists(dir)) << "a refused command line made a run directory";
}

TEST(BadCommandLine, EachProcessRefusesBadFlags) {
  const std::string leg = kBin + "/leg_controller";
  for (const Refusal& r : std::vector<Refusal>{
           {{leg}, {"--leg is required"}},
           {{leg, "--leg", "XX"}, {"--leg", "XX", "RF", "LH"}},
           {{leg, "--leg"}, {"--leg"}},
           {{leg, "--leg", "RF", "--domain", "999"}, {"--domain", "999", "0 to 232"}},
           {{leg, "--leg", "RF", "--bogus"}, {"--bogus"}},
       })
    expect_refused(r);
  for (const std::string& p : {kBin + "/simulator", kBin + "/body_reflex"})
    for (const Refusal& r : std::vector<Refusal>{
             {{p, "--domain", "999"}, {"--domain", "999", "0 to 232"}},
             {{p, "--domain", "-1"}, {"--domain", "-1"}},
             {{p, "--domain", "abc"}, {"--domain", "abc"}},
             {{p, "--domain"}, {"--domain"}},
             {{p, "--bogus"}, {"--bogus"}},
             {{p, "extra"}, {"extra"}},
         })
      expect_refused(r);
}

TEST(BadCommandLine, HelpIsNotARefusal) {
  for (const std::string& p : {kBin + "/orchestrator", kBin + "/simulator", kBin + "/body_reflex", kBin + "/leg_controller"}) {
    std::string out;
    EXPECT_EQ(run({p, "--help"}, &out), 0) << p << ": " << out;
    EXPECT_NE(out.find("--help"), std::string::npos) << p << ": " << out;
  }
}

// A robot the plant cannot be built from is a bad scenario too: refused with exit status 2 and the URDF's own
// message before a run directory is made or a process is started, in both modes.
TEST(BadRobot, AUrdfThePlantCannotUseIsRefusedBeforeAnythingStarts) {
  const std::string urdf = slurp(kSrc + "/robots/laikago_like.urdf");
  ASSERT_NE(urdf.find("\"RF_foot\""), std::string::npos);
  struct Case {
    std::string name, text, says;
  };
  std::string no_foot = urdf, negative = urdf;
  for (auto at = no_foot.find("\"RF_foot\""); at != std::string::npos; at = no_foot.find("\"RF_foot\"", at))
    no_foot.replace(at, 9, "\"RF_toe\"");
  const auto mass = negative.find("<mass value=\"");
  ASSERT_NE(mass, std::string::npos);
  negative.insert(mass + 13, "-");
  for (const Case& c : {Case{"syntax", urdf.substr(0, urdf.size() / 2), "URDF parse error"},
                        Case{"no_foot", no_foot, "the plant needs link 'RF_foot'"},
                        Case{"negative_mass", negative, "kg must be positive and finite"}}) {
    const std::string file = ::testing::TempDir() + "/bad_" + c.name + "_" + std::to_string(getpid()) + ".urdf";
    std::ofstream(file) << c.text;
    const std::string named = fs::canonical(file).string();  // as the scenario resolves it
    for (const char* mode : {"dds", "inprocess"}) {
      const std::string dir = fresh_dir("badrobot");
      std::string out;
      EXPECT_EQ(run(orchestrator_run(mode, dir, test_domain(), {"robot=" + file}), &out), 2) << c.name << ": " << out;
      EXPECT_NE(out.find("orchestrator: bad scenario: " + named + ": "), std::string::npos) << c.name << ": " << out;
      EXPECT_NE(out.find(c.says), std::string::npos) << c.name << ": " << out;
      EXPECT_FALSE(fs::exists(dir)) << c.name << " " << mode << ": a run directory (and so processes)";
    }
    fs::remove(file);
  }
}

namespace {

constexpr std::uint32_t kTicks = 3 * 60;  // of the runs below: duration=3 at 60 Hz

// A participant of the test on a run's domain: it learns the run's nonce from the simulator's status and the tick
// being run from leg/RF/sensor, and writes samples of its own on the run's tick topics with the project's QoS (so they
// match and are delivered as the processes' own are).
class Intruder {
 public:
  explicit Intruder(int domain)
      : node_("intruder", domain),
        status_(node_.reader(node_.topic<msg::ProcessStatusPubSubType>(ndds::kStatusTopic), ndds::Role::kControl)),
        sensor_in_(node_.reader(node_.topic<msg::LegSensorPubSubType>(ndds::leg_sensor_topic(0)), ndds::Role::kTick)),
        command_(node_.writer(node_.topic<msg::LegCommandPubSubType>(ndds::leg_command_topic(0)), ndds::Role::kTick)),
        sensor_(node_.writer(node_.topic<msg::LegSensorPubSubType>(ndds::leg_sensor_topic(0)), ndds::Role::kTick)),
        reflex_(node_.writer(node_.topic<msg::ReflexCommandPubSubType>(ndds::reflex_topic(0)), ndds::Role::kTick)),
        body_(node_.writer(node_.topic<msg::BodyStatePubSubType>(ndds::kBodyStateTopic), ndds::Role::kTick)) {}

  // The nonce of the run once the simulator says it runs it (0 until then): its RUNNING status comes before its
  // first tick, from a writer matched before the run began (the orchestrator, attached late, may be discovered
  // after the run's first ticks).
  std::uint64_t run() {
    msg::ProcessStatus st;
    while (ndds::take_one(status_, st))
      if (st.name() == "simulator" && st.state() == msg::STATUS_RUNNING) run_ = st.run();
    return run_;
  }

  // The newest tick the simulator has sent to RF, or -1 (the intruder's own samples come back to it too: those
  // beyond the run are not the simulator's).
  long tick() {
    msg::LegSensor s;
    while (ndds::take_one(sensor_in_, s))
      if (s.run() == run_ && s.tick() < kTicks) tick_ = std::max<long>(tick_, static_cast<long>(s.tick()));
    return tick_;
  }

  // A command for RF from run `run` answering `tick`, with set points far from any the circuit would send.
  void command(std::uint64_t run, std::uint32_t tick) {
    msg::LegCommand c;
    c.run(run);
    c.tick(tick);
    c.t(tick / 60.0);
    c.q_cmd({0.9, -0.9, 1.5});
    c.gamma1(7);
    c.o1(0.5);
    c.o2(-0.5);
    c.fe(99);
    c.rfx_hip2(0.3);
    c.rfx_knee(-0.3);
    c.reflex_tick(static_cast<std::int32_t>(tick) - 1);
    command_->write(&c);
  }
  void sensor(std::uint64_t run, std::uint32_t tick) {
    msg::LegSensor s;
    s.run(run);
    s.tick(tick);
    s.t(tick / 60.0);
    s.phase(msg::PHASE_RUNNING);
    s.q({0.5, 0.5, 0.5});
    s.grf(400);
    s.contact(true);
    sensor_->write(&s);
  }
  void reflex(std::uint64_t run, std::uint32_t tick) {
    msg::ReflexCommand r;
    r.run(run);
    r.tick(tick);
    r.t(tick / 60.0);
    r.hip2(0.8);
    r.knee(-0.8);
    reflex_->write(&r);
  }
  void body(std::uint64_t run, std::uint32_t tick) {
    msg::BodyState b;
    b.run(run);
    b.tick(tick);
    b.t(tick / 60.0);
    b.phase(msg::PHASE_RUNNING);
    b.roll(0.4);
    b.pitch(-0.4);
    b.grf({200, 200, 200, 200});
    body_->write(&b);
  }

  // Waits until the six processes' status writers are matched, the simulator reads leg/RF/command, leg RF reads
  // leg/RF/sensor (beside the intruder's own reader) and reflex/RF, and the body reflex reads body/state.
  bool wait_matched(std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (ndds::matched_writers(status_) >= 6 && ndds::matched_readers(command_) >= 1 && ndds::matched_readers(sensor_) >= 2 &&
          ndds::matched_readers(reflex_) >= 1 && ndds::matched_readers(body_) >= 1)
        return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  ndds::Node node_;
  ndds::fdds::DataReader* status_;
  ndds::fdds::DataReader* sensor_in_;
  ndds::fdds::DataWriter* command_;
  ndds::fdds::DataWriter* sensor_;
  ndds::fdds::DataWriter* reflex_;
  ndds::fdds::DataWriter* body_;
  std::uint64_t run_ = 0;
  long tick_ = -1;
};

// Runs the flat scenario over DDS in lockstep while `craft(intruder, run, tick)` is called for each tick the
// simulator sends that the intruder sees, and checks the run's telemetry against the in-process run's, value for
// value. The six processes are started by the test and the orchestrator attached only once every reader the
// intruder writes to has matched it, so that its samples reach the processes from the first tick on. A run in which
// the loaded machine made a liveliness lapse (a leg or the reflex seen lost, or a leg that went on without the
// reflex: summary.json's reflex_missed) is another run than the in-process one, whatever the intruder did: it is
// made again, up to three times in all. Returns the number of ticks crafted for in the run compared.
long expect_run_unaffected(const std::string& name, int domain,
                           const std::function<void(Intruder&, std::uint64_t, std::uint32_t)>& craft) {
  const std::vector<std::string> sets{"duration=3", "hold_until=1"};
  const std::string inp = fresh_dir(name + "_inproc"), dds = fresh_dir(name + "_dds");
  std::string log;
  EXPECT_EQ(run(orchestrator_run("inprocess", inp, domain, sets), &log), 0) << log;
  long crafted = 0;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    fs::remove_all(dds);
    Intruder intruder(domain);
    const std::vector<Proc> procs = start_run_processes(name, domain, {"RF", "RH", "LF", "LH"});
    const bool matched = intruder.wait_matched(std::chrono::seconds(30));
    EXPECT_TRUE(matched) << "the intruder's writers were not matched by the run's processes within 30 s";
    auto argv = orchestrator_run("dds", dds, domain, sets);
    argv.push_back("--attach");
    const Proc orch = start(argv, ::testing::TempDir() + "/" + name + "_orch.txt");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);  // a hang only
    long last = -1;
    crafted = 0;
    int st = -1;
    while (matched && std::chrono::steady_clock::now() < deadline) {
      if (waitpid(orch.pid, &st, WNOHANG) == orch.pid) break;
      st = -1;
      const std::uint64_t r = intruder.run();
      const long t = r ? intruder.tick() : -1;
      if (t > last) {
        craft(intruder, r, static_cast<std::uint32_t>(t));
        last = t;
        ++crafted;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (st == -1) kill_group(orch);
    std::cout << name << ": crafted samples at " << crafted << " ticks, the last at tick " << last << "\n";
    // A start-up that never reached tick 0 (the simulator ended it: a process never alive at its reader) is made
    // again like a lapse, since nothing ran; the third one counts as a failure.
    const bool failed_start = st != -1 && WIFEXITED(st) && WEXITSTATUS(st) != 0 && never_ticked(dds) && attempt < 3;
    for (const auto& p : procs) {  // they leave on the run's STOP
      const int pst = wait_exit(p, std::chrono::seconds(10));
      if (pst == -1) kill_group(p);
      if (!failed_start) {
        EXPECT_TRUE(pst != -1 && WIFEXITED(pst) && WEXITSTATUS(pst) == 0) << p.out << ": " << slurp(p.out);
      }
    }
    if (failed_start) {
      std::cout << name << ": run " << attempt << " never reached tick 0 (" << slurp(orch.out) << "): made again\n";
      continue;
    }
    EXPECT_TRUE(st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 0) << slurp(orch.out);
    if (!liveliness_lapsed(dds)) break;
    std::cout << name << ": run " << attempt << " had a liveliness lapse (events.csv, summary.json's reflex_missed)"
              << (attempt < 3 ? ": made again\n" : ": three in a row, not compared\n");
    if (attempt == 3) return crafted;
  }
  const auto a = rows_without_loop_us(dds + "/telemetry.csv"), b = rows_without_loop_us(inp + "/telemetry.csv");
  EXPECT_EQ(a.size(), 3u * 60u + 1u);
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (a[i] != b[i]) {
      ADD_FAILURE() << "first difference at line " << i + 1 << ":\n" << a[i] << "\nin-process:\n" << b[i];
      break;
    }
  return crafted;
}

}  // namespace

// Commands on leg/RF/command that the simulator must not use: of another run (a stale process of an earlier run
// on the same domain), of a tick the simulator has not sent yet, of a tick already past.
TEST(MalformedSamples, CommandsOfAnotherRunOrTickDoNotChangeALockstepRun) {
  const long crafted = expect_run_unaffected(
      "crafted_commands", test_domain(), [](Intruder& in, std::uint64_t run, std::uint32_t tick) {
        in.command(run + 1, tick);                   // another run's nonce, this tick
        in.command(run, tick + 1000);                // far ahead
        in.command(run, 0xFFFFFFFFu);                // the last tick there could be
        if (tick >= 30) in.command(run, tick - 30);  // far behind
        if (tick >= 1) in.command(run, tick - 1);    // just behind
      });
  EXPECT_GE(crafted, 60) << "crafted for too few of the run's 180 ticks to tell";
}

// Sensors, reflexes and body states of another run (or of none: nonce 0) on the topics the leg controller and
// the body reflex read.
TEST(MalformedSamples, SamplesOfAnotherRunDoNotChangeALockstepRun) {
  const long crafted = expect_run_unaffected(
      "crafted_others", test_domain(), [](Intruder& in, std::uint64_t run, std::uint32_t tick) {
        for (const std::uint64_t other : {run + 1, run - 1, std::uint64_t{0}}) {
          in.sensor(other, tick + 1);
          in.reflex(other, tick);
          in.body(other, tick + 1);
        }
      });
  EXPECT_GE(crafted, 60) << "crafted for too few of the run's 180 ticks to tell";
}

// Samples of the run's own nonce but of ticks no run of this scenario reaches (a corrupted or forged tick): the
// leg controller and the body reflex do not answer them, and go on answering the simulator's own ticks.
TEST(MalformedSamples, SamplesOfATickBeyondTheRunDoNotChangeALockstepRun) {
  const long crafted = expect_run_unaffected(
      "crafted_beyond", test_domain(), [](Intruder& in, std::uint64_t run, std::uint32_t tick) {
        for (const std::uint32_t beyond : {0xFFFFFFFFu, 180u + tick, 1000000u}) {
          in.sensor(run, beyond);
          in.reflex(run, beyond);
          in.body(run, beyond);
        }
      });
  EXPECT_GE(crafted, 60) << "crafted for too few of the run's 180 ticks to tell";
}

namespace {

// Leg RF's controller played by the test: it says READY and RUNNING as a leg does (and reads its reflex, unused),
// and answers every tick the simulator sends RF. With `bad` its answers are bad by design: non-finite set points
// at every fifth tick, set points far beyond every joint's range at the next, and before each answer a stale
// command of three ticks before; else each holds the leg where it is. With a `silence`, it asserts its
// liveliness (leg/RF/alive) not at all before the run's START and for that long after it (a leg frozen as the run
// starts).
class PlayedLeg {
 public:
  explicit PlayedLeg(int domain, bool bad = true, std::chrono::milliseconds silence = {})
      : bad_(bad),
        silence_(silence),
        node_("leg_RF", domain),
        control_(node_.reader(node_.topic<msg::RunControlPubSubType>(ndds::kControlTopic), ndds::Role::kControl)),
        sensor_(node_.reader(node_.topic<msg::LegSensorPubSubType>(ndds::leg_sensor_topic(0)), ndds::Role::kTick)),
        command_(node_.writer(node_.topic<msg::LegCommandPubSubType>(ndds::leg_command_topic(0)), ndds::Role::kTick)),
        alive_(node_.writer(node_.topic<msg::AliveTokenPubSubType>(ndds::leg_alive_topic(0)), ndds::Role::kAlive)),
        reflex_(node_.reader(node_.topic<msg::ReflexCommandPubSubType>(ndds::reflex_topic(0)), ndds::Role::kTick)),
        status_(node_, "leg_RF") {}

  long nonfinite = 0, beyond = 0, stale = 0;  // of each kind, sent

  // Forgets the run (and what it sent in it), for a run made again: READY again, then the next START.
  void restart() {
    ready_ = false;
    run_ = 0;
    answered_ = -1;
    started_ = {};
    nonfinite = beyond = stale = 0;
  }

  // One pass: follows run/control, asserts liveliness, and answers the sensors that have come.
  void poll() {
    const auto now = std::chrono::steady_clock::now();
    if (!ready_ && ndds::matched_writers(sensor_) > 0 && ndds::matched_readers(command_) > 0) {
      ready_ = true;
      status_.publish(msg::STATUS_READY, 0);
    }
    const bool silent = silence_.count() > 0 && (run_ == 0 || now - started_ < silence_);
    if (ready_ && !silent && now - last_assert_ >= ndds::kLivelinessAssertPeriod) {
      alive_->assert_liveliness();
      last_assert_ = now;
    }
    msg::RunControl c;
    while (ndds::take_one(control_, c))
      if (c.command() == msg::CONTROL_START && run_ == 0) {
        run_ = c.run();
        started_ = now;
        status_.publish(msg::STATUS_RUNNING, run_);
      } else if (c.command() == msg::CONTROL_STOP && c.run() == run_ && run_ != 0) {
        status_.publish(msg::STATUS_STOPPED, run_);
      }
    msg::LegSensor s;
    while (ndds::take_one(sensor_, s)) {
      if (run_ == 0 || s.run() != run_ || static_cast<long>(s.tick()) <= answered_) continue;
      answered_ = s.tick();
      if (bad_ && s.tick() >= 3) {
        write(s, s.tick() - 3, {s.q()[0], s.q()[1], s.q()[2]});
        ++stale;
      }
      std::array<double, 3> q{s.q()[0], s.q()[1], s.q()[2]};  // hold where it is
      if (bad_ && s.tick() % 5 == 1) {
        q = {std::nan(""), s.q()[1], std::numeric_limits<double>::infinity()};
        ++nonfinite;
      } else if (bad_ && s.tick() % 5 == 2) {
        q = {5.0, -5.0, 5.0};
        ++beyond;
      }
      write(s, s.tick(), q);
    }
  }

 private:
  void write(const msg::LegSensor& s, std::uint32_t tick, const std::array<double, 3>& q) {
    msg::LegCommand c;
    c.run(run_);
    c.tick(tick);
    c.t(s.t());
    c.q_cmd(q);
    c.reflex_tick(-1);
    command_->write(&c);
  }

  bool bad_;
  std::chrono::milliseconds silence_;
  std::chrono::steady_clock::time_point started_{};
  ndds::Node node_;
  ndds::fdds::DataReader* control_;
  ndds::fdds::DataReader* sensor_;
  ndds::fdds::DataWriter* command_;
  ndds::fdds::DataWriter* alive_;
  ndds::fdds::DataReader* reflex_;  // not used: the body reflex is ready once every leg reads its reflex
  ndds::StatusPublisher status_;
  bool ready_ = false;
  std::chrono::steady_clock::time_point last_assert_{};
  std::uint64_t run_ = 0;
  long answered_ = -1;
};

// Runs a 3 s lockstep scenario over DDS on test_domain() into `dir`, with leg RF played by `leg` and the other
// processes started here, attached; true if the orchestrator ended the run well (else its output and the
// simulator's log are added to the failure). A start-up that never reached tick 0 (the simulator ended it: a
// process never alive at its reader, never_ticked) is made again with fresh processes, up to three runs in all, as
// the orchestrator does for the processes it starts itself.
::testing::AssertionResult run_with_played_leg(PlayedLeg& leg, const std::string& name, const std::string& dir) {
  const int domain = test_domain();
  std::string failure;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    fs::remove_all(dir);
    leg.restart();
    const std::vector<Proc> procs = start_run_processes(name, domain, {"RH", "LF", "LH"});  // RF is `leg`
    auto argv = orchestrator_run("dds", dir, domain, {"duration=3", "hold_until=1"});
    argv.push_back("--attach");
    const Proc orch = start(argv, ::testing::TempDir() + "/" + name + "_orch.txt");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);  // a hang only
    int st = -1;
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(orch.pid, &st, WNOHANG) == orch.pid) break;
      st = -1;
      leg.poll();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (st == -1) kill_group(orch);
    for (const auto& p : procs) {  // they leave on the run's STOP
      const int pst = wait_exit(p, std::chrono::seconds(10));
      if (pst == -1) kill_group(p);
    }
    if (st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 0) return ::testing::AssertionSuccess();
    failure = slurp(orch.out) + "\nsimulator:\n" + slurp(procs[0].out);
    if (st == -1 || !never_ticked(dir)) break;
    std::cout << name << ": run " << attempt << " never reached tick 0 (" << slurp(orch.out) << ")"
              << (attempt < 3 ? ": made again\n" : "\n");
  }
  return ::testing::AssertionFailure() << failure;
}

}  // namespace

// A leg whose controller answers non-finite, out-of-range and stale commands: the plant holds the leg's last good
// set point at a non-finite one (Plant tests show it is exactly as if that one had been sent again) and clamps
// one beyond a joint's range; the stale ones are ignored; each is counted in summary.json, and the run completes.
TEST(MalformedSamples, ALegAnsweringNonFiniteOutOfRangeOrStaleCommandsIsRefusedClampedAndCounted) {
  PlayedLeg bad(test_domain());
  const std::string dir = fresh_dir("bad_leg");
  ASSERT_TRUE(run_with_played_leg(bad, "bad_leg", dir));
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_EQ(json_number(summary, "refused"), bad.nonfinite) << summary;  // each answered a tick and was used
  EXPECT_GE(json_number(summary, "clamped"), bad.beyond) << summary;
  EXPECT_EQ(json_number(summary, "stale"), bad.stale) << summary;
  EXPECT_EQ(json_number(summary, "foreign"), 0) << summary;
  EXPECT_EQ(bad.nonfinite, 36);  // ticks 1, 6, ..., 176 of the 180
  // The plant stayed finite throughout: every column is, but the commands as RF sent them (q_cmd1-3).
  std::ifstream f(dir + "/telemetry.csv");
  std::string line;
  std::getline(f, line);
  std::vector<bool> sent_by_leg;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) sent_by_leg.push_back(c.rfind("RF_q_cmd", 0) == 0);
  long rows = 0;
  while (std::getline(f, line)) {
    ++rows;
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string c; std::getline(ls, c, ','); ++k)
      if (k > 2 && !sent_by_leg.at(k)) {
        ASSERT_TRUE(std::isfinite(std::stod(c))) << "row " << rows << " column " << k;
      }
  }
  EXPECT_EQ(rows, 180);
}

// A leg RUNNING whose command writer stays not alive at the simulator for a second before tick 0 (here one that
// asserts it not at all until 3 s after the START) is waited for with its reader made again, once (wait_for_peers in
// simulator/main.cpp): summary.json counts it, and the run starts once the leg asserts again and completes with
// the leg never lost.
TEST(MalformedSamples, ALegSilentAtTheStartIsWaitedForWithItsReaderMadeAgain) {
  PlayedLeg silent(test_domain(), false, std::chrono::milliseconds(3000));
  const std::string dir = fresh_dir("silent_leg");
  ASSERT_TRUE(run_with_played_leg(silent, "silent_leg", dir));
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_EQ(json_number(summary, "readers_renewed"), 1) << summary;
  EXPECT_EQ(json_number(summary, "refused"), 0) << summary;
  EXPECT_NE(slurp(::testing::TempDir() + "/silent_leg_sim.txt").find("leg_RF is RUNNING and its writer matched but not alive"),
            std::string::npos);
  const std::string events = slurp(dir + "/events.csv");
  EXPECT_EQ(events.find("leg_lost"), std::string::npos) << events;
  std::ifstream f(dir + "/telemetry.csv");
  long rows = -1;
  for (std::string line; std::getline(f, line);) ++rows;
  EXPECT_EQ(rows, 180);
}
