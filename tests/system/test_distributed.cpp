// End-to-end properties of the distributed system: the lockstep DDS run equals the in-process run, each leg
// controller subscribes only to its own leg's topics (as seen by DDS discovery), processes leave cleanly on
// SIGTERM, a run whose processes were all SIGKILLed leaves nothing in the way of the next, and a bad scenario is
// refused before any process starts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

namespace fs = std::filesystem;
using namespace std::chrono_literals;

#include "system_helpers.hpp"

using namespace neuroloco_test;

// The distributed system is proven by the reference: the lockstep DDS run and the in-process run of the same
// scenario write the same telemetry, value for value, apart from the wall-clock column.
TEST(Distributed, LockstepDdsRunEqualsInProcessRun) {
  const std::vector<std::string> sets{"duration=7", "hold_until=2"};
  const std::string dds_dir = fresh_dir("dds"), inp_dir = fresh_dir("inproc");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("dds", dds_dir, test_domain(), sets), &log), 0) << log;
  ASSERT_EQ(run(orchestrator_run("inprocess", inp_dir, test_domain(), sets), &log), 0) << log;
  const auto a = rows_without_loop_us(dds_dir + "/telemetry.csv");
  const auto b = rows_without_loop_us(inp_dir + "/telemetry.csv");
  ASSERT_EQ(a.size(), 7u * 60u + 1u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "first difference at line " << i + 1;
  // The robot did move (the comparison is not of two idle runs).
  EXPECT_NE(a[100], a[400]);
  // Secured by default: every process with its own identity.
  for (const char* p : {"simulator", "body_reflex", "leg_RF", "leg_RH", "leg_LF", "leg_LH"})
    EXPECT_NE(slurp(dds_dir + "/logs/" + p + ".log").find(std::string("DDS Security on (identity ") + p + " of "),
              std::string::npos)
        << p;
  for (const char* f : {"scenario.yaml", "events.csv", "summary.json"}) EXPECT_TRUE(fs::exists(dds_dir + "/" + f)) << f;
  EXPECT_NE(slurp(dds_dir + "/events.csv").find(",drop,"), std::string::npos);
  const std::string summary = slurp(dds_dir + "/summary.json");
  for (const char* k : {"\"wall_s\"", "\"rtf\"", "\"startup_s\"", "\"loop_us_p50\"", "\"loop_us_p99\"",
                        "\"late_commands\"", "\"distance_m\"", "\"max_abs_roll\"", "\"max_abs_pitch\"", "\"gamma_mean\""})
    EXPECT_NE(summary.find(k), std::string::npos) << k;
}

// Every feedback variant but the paper's default over DDS equals its in-process run: the foot's 3-D force that
// lab_code feeds back reaches its leg on leg/<L>/sensor, and the variants' state stays within each leg.
TEST(Distributed, FeedbackVariantsOverDdsEqualTheirInProcessRuns) {
  for (const char* variant : {"lab_code", "phase_reset", "tegotae"}) {
    const std::vector<std::string> sets{"duration=4", "hold_until=1", std::string("controller.feedback=") + variant};
    const std::string dds_dir = fresh_dir(std::string("dds_") + variant), inp_dir = fresh_dir(std::string("inp_") + variant);
    std::string log;
    ASSERT_EQ(run(orchestrator_run("dds", dds_dir, test_domain(), sets), &log), 0) << variant << ": " << log;
    ASSERT_EQ(run(orchestrator_run("inprocess", inp_dir, test_domain(), sets), &log), 0) << variant << ": " << log;
    const auto a = rows_without_loop_us(dds_dir + "/telemetry.csv");
    const auto b = rows_without_loop_us(inp_dir + "/telemetry.csv");
    ASSERT_EQ(a.size(), 4u * 60u + 1u) << variant;
    ASSERT_EQ(a.size(), b.size()) << variant;
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << variant << ": first difference at line " << i + 1;
  }
}

// The latency instrumentation of a DDS run is sane: every tick has one sample per leg, no time is negative, and
// a leg's three parts (to the leg, its computation, back) fit in the tick's round trip.
TEST(Distributed, LatencyOfEveryTickIsRecordedAndAddsUp) {
  const std::string dir = fresh_dir("latency");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("dds", dir, test_domain(), {"duration=3", "hold_until=1"}), &log), 0) << log;
  std::ifstream f(dir + "/latency.csv");
  std::string line;
  std::getline(f, line);
  ASSERT_EQ(line, "tick,leg,to_leg_us,compute_us,to_sim_us,loop_us");
  std::map<long, std::set<std::string>> legs_of_tick;
  long rows = 0;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string tick, leg, a, b, c, loop;
    std::getline(ls, tick, ',');
    std::getline(ls, leg, ',');
    std::getline(ls, a, ',');
    std::getline(ls, b, ',');
    std::getline(ls, c, ',');
    std::getline(ls, loop, ',');
    const double to_leg = std::stod(a), compute = std::stod(b), to_sim = std::stod(c), total = std::stod(loop);
    EXPECT_GE(to_leg, 0) << line;
    EXPECT_GE(compute, 0) << line;
    EXPECT_GE(to_sim, 0) << line;
    EXPECT_LE(to_leg + compute + to_sim, total + 0.2) << line;  // each printed to 0.1 us
    legs_of_tick[std::stol(tick)].insert(leg);
    ++rows;
  }
  EXPECT_EQ(rows, 3 * 60 * 4);
  ASSERT_EQ(legs_of_tick.size(), 180u);
  for (const auto& [tick, legs] : legs_of_tick) EXPECT_EQ(legs.size(), 4u) << "tick " << tick;
  const std::string summary = slurp(dir + "/summary.json");
  for (const char* k : {"\"latency\"", "\"to_leg_us\"", "\"compute_us\"", "\"to_sim_us\""})
    EXPECT_NE(summary.find(k), std::string::npos) << k;
}

// Impaired links (scenario key impair): the round trip grows by twice the one-way delay, the transports drop
// the configured share of datagrams, and the run still completes with its figures.
TEST(Distributed, ImpairedRunHasTheConfiguredDelayAndLoss) {
  const double delay_ms = 4, loss = 0.05;
  const std::string plain = fresh_dir("plain"), impaired = fresh_dir("impaired");
  const std::vector<std::string> sets{"duration=3", "hold_until=1"};
  std::vector<std::string> with = sets;
  with.push_back("impair=delay_ms=4,loss=0.05,seed=7");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("dds", plain, test_domain(), sets), &log), 0) << log;
  auto argv = orchestrator_run("dds", impaired, test_domain(), with);
  argv.erase(std::find(argv.begin(), argv.end(), "--no-figures"));
  ASSERT_EQ(run(argv, &log), 0) << log;
  EXPECT_EQ(rows_without_loop_us(impaired + "/telemetry.csv").size(), 3u * 60u + 1u);
  EXPECT_TRUE(fs::exists(impaired + "/figures")) << log;
  bool png = false;
  for (const auto& e : fs::directory_iterator(impaired + "/figures")) png = png || e.path().extension() == ".png";
  EXPECT_TRUE(png) << "no figure in " << impaired << "/figures";

  // Every sensor sample reached its leg, and every command the simulator, no sooner than the configured delay
  // after it was sent (a physical lower bound, which load only raises; the plain run's are far below it). Read
  // from each run's own latency.csv: a comparison of two runs' times would rest on the machine being as busy in
  // both.
  auto min_latency = [](const std::string& dir, int column) {
    std::ifstream f(dir + "/latency.csv");
    std::string line;
    std::getline(f, line);
    double lo = 1e18;
    while (std::getline(f, line)) {
      std::stringstream ls(line);
      std::string x;
      for (int k = 0; k <= column && std::getline(ls, x, ','); ++k) {
      }
      lo = std::min(lo, std::stod(x));
    }
    return lo;
  };
  const double to_leg = min_latency(impaired, 2), to_sim = min_latency(impaired, 4);
  std::cout << "least one-way latency, impaired: to the leg " << to_leg << " us, to the simulator " << to_sim
            << " us; plain: " << min_latency(plain, 2) << " and " << min_latency(plain, 4) << " us\n";
  EXPECT_GE(to_leg, delay_ms * 1000 * 0.95);
  EXPECT_GE(to_sim, delay_ms * 1000 * 0.95);
  EXPECT_LT(min_latency(plain, 2), delay_ms * 1000 * 0.95) << "the plain run is not delayed";

  // The impaired processes' own counts, from their logs: the loss matches the configured rate.
  double sent = 0, dropped = 0;
  for (const char* p : {"simulator", "leg_RF", "leg_RH", "leg_LF", "leg_LH"}) {
    const std::string text = slurp(impaired + "/logs/" + p + ".log");
    const auto at = text.find("impaired transport: sent ");
    ASSERT_NE(at, std::string::npos) << p << ": " << text;
    unsigned long long s = 0, d = 0;
    ASSERT_EQ(std::sscanf(text.c_str() + at, "impaired transport: sent %llu, dropped %llu", &s, &d), 2) << text;
    sent += static_cast<double>(s);
    dropped += static_cast<double>(d);
  }
  const double sigma = std::sqrt(loss * (1 - loss) / sent);
  std::cout << "datagrams sent " << sent << ", dropped " << dropped / sent << "\n";
  ASSERT_GT(sent, 1000);
  EXPECT_NEAR(dropped / sent, loss, 4.5 * sigma);
  EXPECT_EQ(slurp(plain + "/logs/simulator.log").find("impaired"), std::string::npos);
}

// The run does not depend on the order and timing in which its processes start: the six are started by hand in
// a shuffled order, up to 2 s apart, and an attached orchestrator (as in docker-compose) records the same run
// as the in-process one, value for value.
TEST(Distributed, StaggeredStartsInAnyOrderGiveTheSameRun) {
  const std::vector<std::string> sets{"duration=4", "hold_until=1"};
  const std::string inp = fresh_dir("stagger_inproc");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("inprocess", inp, test_domain(), sets), &log), 0) << log;
  const auto reference = rows_without_loop_us(inp + "/telemetry.csv");
  std::mt19937 rng(20261213);
  for (int trial = 0; trial < 2; ++trial) {
    const int domain = test_domain(trial);
    std::vector<std::vector<std::string>> procs{{kBin + "/simulator"}, {kBin + "/body_reflex"}};
    for (const char* leg : {"RF", "RH", "LF", "LH"}) procs.push_back({kBin + "/leg_controller", "--leg", leg});
    std::shuffle(procs.begin(), procs.end(), rng);
    const std::string dir = fresh_dir("stagger_" + std::to_string(trial));
    auto argv = orchestrator_run("dds", dir, domain, sets);
    argv.push_back("--attach");
    std::vector<Proc> started;
    // The orchestrator first or last, at random: it waits for the others either way.
    const bool orchestrator_first = rng() % 2 == 0;
    Proc orch;
    if (orchestrator_first) orch = start(argv, ::testing::TempDir() + "/stagger_orch.txt");
    std::string order;
    for (auto& p : procs) {
      const int delay_ms = static_cast<int>(rng() % 700);  // 5 gaps: up to ~2 s from the first to the last
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      p.insert(p.end(), {"--domain", std::to_string(domain)});
      started.push_back(start(p, ::testing::TempDir() + "/stagger_" + std::to_string(started.size()) + ".txt"));
      order += fs::path(p[0]).filename().string() + (p.size() > 3 ? " " + p[2] : "") + " +" +
               std::to_string(delay_ms) + "ms, ";
    }
    if (!orchestrator_first) orch = start(argv, ::testing::TempDir() + "/stagger_orch.txt");
    const int st = wait_exit(orch, std::chrono::seconds(120));
    if (st == -1) kill_group(orch);
    for (const auto& p : started) {  // they leave on the run's STOP
      const int pst = wait_exit(p, std::chrono::seconds(10));
      EXPECT_TRUE(pst != -1 && WIFEXITED(pst) && WEXITSTATUS(pst) == 0) << p.out << ": " << slurp(p.out);
      if (pst == -1) kill_group(p);
    }
    ASSERT_TRUE(st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 0) << order << slurp(orch.out);
    const auto rows = rows_without_loop_us(dir + "/telemetry.csv");
    ASSERT_EQ(rows.size(), reference.size()) << order;
    for (std::size_t i = 0; i < rows.size(); ++i) ASSERT_EQ(rows[i], reference[i]) << order << "line " << i + 1;
    std::cout << "start order: " << order << (orchestrator_first ? "orchestrator first" : "orchestrator last") << "\n";
  }
}

// Bad scenarios are refused before any process starts, naming the key and what is allowed.
TEST(Distributed, RefusesABadScenarioBeforeStartingAnyProcess) {
  struct Case {
    std::string set, expect;
  };
  for (const Case& c : {Case{"controller.MI=0.5", "controller.MI = 0.5 is out of range [0.02, 0.2]"},
                        Case{"controller.Mi=0.05", "did you mean 'controller.MI'"},
                        Case{"robot=no/such.urdf", "no such URDF"}, Case{"timing=fast", "not one of lockstep, realtime"},
                        Case{"duration=nan", "not a finite number"}}) {
    const std::string dir = fresh_dir("bad");
    std::string log;
    EXPECT_EQ(run(orchestrator_run("dds", dir, test_domain(), {c.set}), &log), 2) << c.set << ": " << log;
    EXPECT_NE(log.find(c.expect), std::string::npos) << c.set << ": " << log;
    EXPECT_FALSE(fs::exists(dir)) << "a run directory (and so processes) for " << c.set;
  }
}

// A start-up that does not come together is made again, unsecured as secured: here a leg's program exits before
// its first start-up is ready (a wrapper in a copy of the bin folder, which runs the real leg controller from the
// second start on), and the run completes from the second attempt, equal in length to any other.
TEST(Distributed, AStartUpWithAProcessDeadBeforeTheRunIsMadeAgain) {
  const fs::path bin = fs::path(fresh_dir("startup_bin"));
  fs::create_directories(bin);
  fs::copy_file(kBin + "/orchestrator", bin / "orchestrator");  // its own folder is where it finds the others
  for (const char* exe : {"simulator", "body_reflex"}) fs::create_symlink(kBin + "/" + exe, bin / exe);
  {
    std::ofstream w(bin / "leg_controller");
    w << "#!/bin/sh\n"
      << "# the first leg started exits at once; every later start runs the leg controller\n"
      << "if mkdir '" << (bin / "first_start").string() << "' 2>/dev/null; then exit 3; fi\n"
      << "exec '" << kBin << "/leg_controller' \"$@\"\n";
  }
  fs::permissions(bin / "leg_controller", fs::perms::owner_all);
  const std::string dir = fresh_dir("startup_again");
  std::vector<std::string> argv = orchestrator_run("dds", dir, test_domain(), {"duration=1", "hold_until=0.5",
                                                                                 "security.enabled=false"});
  argv[0] = (bin / "orchestrator").string();
  std::string log;
  ASSERT_EQ(run(argv, &log), 0) << log;
  EXPECT_NE(log.find("start-up attempt 1 of 3 failed"), std::string::npos) << log;
  EXPECT_NE(log.find("exited with status 3"), std::string::npos) << log;
  EXPECT_EQ(rows_without_loop_us(dir + "/telemetry.csv").size(), 61u);  // the header and 1 s at 60 Hz
  fs::remove_all(bin);
}

namespace {

// Collects, through DDS discovery, every remote participant's name and the topics of its readers and writers.
class DiscoveryWatcher : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(m_);
    names_[prefix(info.info.m_guid.guidPrefix)] = info.info.m_participantName.to_string();
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(m_);
    readers_[prefix(info.info.guid().guidPrefix)].insert(info.info.topicName().to_string());
  }
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(m_);
    writers_[prefix(info.info.guid().guidPrefix)].insert(info.info.topicName().to_string());
  }
  // Topics of the readers (or writers) of the participant called `name`.
  std::set<std::string> topics(const std::string& name, bool readers) {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& [p, n] : names_)
      if (n == name) return (readers ? readers_ : writers_)[p];
    return {};
  }

 private:
  static std::string prefix(const eprosima::fastrtps::rtps::GuidPrefix_t& g) {
    std::ostringstream s;
    s << g;
    return s.str();
  }
  std::mutex m_;
  std::map<std::string, std::string> names_;
  std::map<std::string, std::set<std::string>> readers_, writers_;
};

}  // namespace

// Decoupling, from DDS discovery itself: each leg controller's readers are its own leg's sensor and reflex
// topics, the body reflex's liveliness and the run control, and it writes only its own command, its own
// liveliness and its status. No leg reads anything of another leg.
TEST(Distributed, EachLegSubscribesOnlyToItsOwnTopics) {
  namespace fdds = eprosima::fastdds::dds;
  const int domain = test_domain();
  std::vector<Proc> procs;
  for (const char* leg : {"RF", "RH", "LF", "LH"})
    procs.push_back(start({kBin + "/leg_controller", "--leg", leg, "--domain", std::to_string(domain)},
                          ::testing::TempDir() + "/leg_" + leg + ".txt"));
  procs.push_back(start({kBin + "/body_reflex", "--domain", std::to_string(domain)}, ::testing::TempDir() + "/br.txt"));
  procs.push_back(start({kBin + "/simulator", "--domain", std::to_string(domain)}, ::testing::TempDir() + "/sim.txt"));

  DiscoveryWatcher watcher;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(static_cast<fdds::DomainId_t>(domain),
                                                           fdds::PARTICIPANT_QOS_DEFAULT, &watcher);
  ASSERT_NE(p, nullptr);
  const std::map<std::string, std::pair<std::set<std::string>, std::set<std::string>>> expected{
      {"leg_RF", {{"leg/RF/sensor", "reflex/RF", "body_reflex/alive", "run/control"}, {"leg/RF/command", "leg/RF/alive", "run/status"}}},
      {"leg_RH", {{"leg/RH/sensor", "reflex/RH", "body_reflex/alive", "run/control"}, {"leg/RH/command", "leg/RH/alive", "run/status"}}},
      {"leg_LF", {{"leg/LF/sensor", "reflex/LF", "body_reflex/alive", "run/control"}, {"leg/LF/command", "leg/LF/alive", "run/status"}}},
      {"leg_LH", {{"leg/LH/sensor", "reflex/LH", "body_reflex/alive", "run/control"}, {"leg/LH/command", "leg/LH/alive", "run/status"}}},
  };
  // Wait until discovery has reported every process's endpoints (or 15 s).
  const auto deadline = std::chrono::steady_clock::now() + 15s;
  bool complete = false;
  while (!complete && std::chrono::steady_clock::now() < deadline) {
    complete = true;
    for (const auto& [name, e] : expected)
      complete = complete && watcher.topics(name, true).size() >= e.first.size() &&
                 watcher.topics(name, false).size() >= e.second.size();
    // ... and the simulator's and the reflex's (started last: on a loaded machine they come later).
    complete = complete && watcher.topics("simulator", true).count("leg/RF/command") &&
               watcher.topics("body_reflex", true).size() >= 2;
    std::this_thread::sleep_for(50ms);
  }
  // A settle for an absence (no endpoint beyond these): one discovered later than this would go unseen, so the
  // pause can only weaken the test, never fail it.
  std::this_thread::sleep_for(300ms);
  for (const auto& [name, e] : expected) {
    EXPECT_EQ(watcher.topics(name, true), e.first) << name << "'s readers";
    EXPECT_EQ(watcher.topics(name, false), e.second) << name << "'s writers";
  }
  // The simulator and the reflex are what legs talk to; they were discovered too.
  EXPECT_EQ(watcher.topics("body_reflex", true), (std::set<std::string>{"body/state", "run/control"}));
  EXPECT_TRUE(watcher.topics("simulator", true).count("leg/RF/command"));
  p->delete_contained_entities();
  factory->delete_participant(p);
  for (const auto& pr : procs) {
    kill(pr.pid, SIGTERM);
    if (wait_exit(pr, 3000ms) == -1) kill_group(pr);
  }
}

// Each process leaves cleanly (exit status 0) within 2 s of SIGTERM, once it is up: its participant discovered
// with its run/status writer (its stop handlers are installed before its participant is made).
TEST(Distributed, ProcessesExitCleanlyOnSigterm) {
  namespace fdds = eprosima::fastdds::dds;
  const int domain = test_domain();
  const std::string d = std::to_string(domain);
  const std::vector<std::pair<std::string, std::vector<std::string>>> cmds{
      {"leg_LH", {kBin + "/leg_controller", "--leg", "LH", "--domain", d}},
      {"body_reflex", {kBin + "/body_reflex", "--domain", d}},
      {"simulator", {kBin + "/simulator", "--domain", d}}};
  DiscoveryWatcher watcher;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(static_cast<fdds::DomainId_t>(domain),
                                                           fdds::PARTICIPANT_QOS_DEFAULT, &watcher);
  ASSERT_NE(p, nullptr);
  for (const auto& [name, cmd] : cmds) {
    const Proc proc = start(cmd, ::testing::TempDir() + "/sigterm.txt");
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (!watcher.topics(name, false).count("run/status") && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(10ms);
    EXPECT_TRUE(watcher.topics(name, false).count("run/status")) << name << " was not discovered within 30 s";
    ASSERT_EQ(kill(proc.pid, SIGTERM), 0);
    const int st = wait_exit(proc, 2000ms);
    if (st == -1) kill_group(proc);
    ASSERT_NE(st, -1) << cmd[0] << " still running 2 s after SIGTERM";
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd[0] << " status " << st << ": " << slurp(proc.out);
  }
  p->delete_contained_entities();
  factory->delete_participant(p);
}

// A run whose processes are all SIGKILLed mid-run leaves a telemetry.csv readable up to its last full row, and
// nothing (shared memory, ports) in the way of the next run.
TEST(Distributed, KilledRunLeavesReadableTelemetryAndNothingInTheWay) {
  const int domain = test_domain();
  const std::string dir = fresh_dir("killed");
  const Proc orch = start(orchestrator_run("dds", dir, domain, {"duration=120", "hold_until=1"}),
                          ::testing::TempDir() + "/killed.txt");
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  std::size_t lines = 0;
  while (std::chrono::steady_clock::now() < deadline && lines < 200) {
    std::this_thread::sleep_for(100ms);
    lines = rows_without_loop_us(dir + "/telemetry.csv").size();
  }
  ASSERT_GE(lines, 200u) << slurp(orch.out);
  kill_group(orch);  // the orchestrator and every process it started: one process group
  ASSERT_TRUE(wait_group_gone(orch.pid, 10s)) << "a process of the killed run is still there";
  std::ifstream f(dir + "/telemetry.csv");
  std::string header;
  std::getline(f, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  std::vector<std::string> rows;
  for (std::string line; std::getline(f, line);) rows.push_back(line);
  ASSERT_GE(rows.size(), 199u);
  for (std::size_t i = 0; i + 1 < rows.size(); ++i)
    ASSERT_EQ(std::count(rows[i].begin(), rows[i].end(), ','), columns) << "row " << i;
  EXPECT_EQ(rows[0].substr(0, 2), "0,");

  std::string log;
  EXPECT_EQ(run(orchestrator_run("dds", fresh_dir("after_kill"), domain, {"duration=3", "hold_until=1"}), &log), 0) << log;
}


// A leg that stops answering for longer than its liveliness lease is lost and the lockstep run goes on without
// it; when it answers again it rejoins (it is sent the current tick again) and the run completes.
TEST(Distributed, PausedLegIsLostThenRejoinsAndTheRunCompletes) {
  const std::string dir = fresh_dir("paused");
  const Proc orch = start(orchestrator_run("dds", dir, test_domain(), {"duration=40", "hold_until=1"}),
                          ::testing::TempDir() + "/paused.txt");
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline && rows_without_loop_us(dir + "/telemetry.csv").size() < 300)
    std::this_thread::sleep_for(50ms);
  const pid_t leg = child_with(orch.pid, "--leg RF");
  ASSERT_GT(leg, 0) << slurp(orch.out);
  kill(leg, SIGSTOP);
  // Paused until the simulator has recorded the loss (its 200 ms lease; 30 s only for a real hang).
  const bool lost = wait_for_text(dir + "/events.csv", ",leg_lost,RF", 30s);
  kill(leg, SIGCONT);
  EXPECT_TRUE(lost) << "leg RF, stopped, was not seen lost within 30 s: " << slurp(dir + "/events.csv");
  const int st = wait_exit(orch, std::chrono::seconds(120));
  if (st == -1) kill_group(orch);
  ASSERT_NE(st, -1) << "the run hung after the leg came back";
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << slurp(orch.out);
  const std::string events = slurp(dir + "/events.csv");
  EXPECT_NE(events.find(",leg_lost,RF"), std::string::npos) << events;
  EXPECT_NE(events.find(",leg_rejoined,RF"), std::string::npos) << events;
  EXPECT_EQ(rows_without_loop_us(dir + "/telemetry.csv").size(), 40u * 60u + 1u);
}


// `orchestrator bench latency` sets the full lockstep tick (wall_s / ticks of a DDS run) beside its floor, the
// UDPv4 fan-out to four and back plus the plant's tick (wall_s / ticks of the same scenario in-process): the floor
// row is that sum, and the ratio printed is the full tick over it. (What the figures are is the machine's; that
// they are put together so is the bench's.)
TEST(Bench, LatencyPrintsTheFloorOfAWholeTickBesideTheFullTick) {
  std::string out;
  ASSERT_EQ(run({kBin + "/orchestrator", "bench", "latency", "--samples", "200"}, &out), 0) << out;
  // The number after a row's name (the first column: p50 for the round trips).
  auto value = [&](const std::string& name) {
    const auto at = out.find(name);
    return at == std::string::npos ? std::nan("") : std::strtod(out.c_str() + at + name.size(), nullptr);
  };
  const double fan_udp = value("Fast DDS fan-out to 4 echoes, UDPv4");
  const double plant = value("in-process tick: the plant and the circuits");
  const double floor = value("floor: fan-out to 4 over UDPv4 (p50) + plant tick");
  const double full = value("full lockstep tick over DDS");
  const double ratio = value("full tick / floor");
  ASSERT_TRUE(std::isfinite(fan_udp) && std::isfinite(plant) && std::isfinite(floor) && std::isfinite(full) &&
              std::isfinite(ratio))
      << out;
  EXPECT_GT(fan_udp, 0);
  EXPECT_GT(plant, 0);
  EXPECT_NEAR(floor, fan_udp + plant, 0.11) << out;  // each printed to 0.1 us
  EXPECT_NEAR(ratio, full / floor, 0.006) << out;     // printed to 0.01
  EXPECT_GT(full, plant) << "the DDS tick cannot be shorter than the plant's part of it: " << out;
}
