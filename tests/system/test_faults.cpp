// Fault injection: the orchestrator kills a process with SIGKILL when the simulator announces the
// scenario's fault, and starts a fresh one at the restart. In lockstep the simulator holds the tick until the
// loss (and later the rejoin) has been seen, so a fault run is as deterministic as a plain one: it must equal
// the in-process run, which models the same fault. The survivors must not grow with repeated restarts.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "system_helpers.hpp"

using namespace neuroloco_test;

namespace {

// The value of "key": NUMBER|true|false|null in the first fault of summary.json (a small reader for a flat object).
std::string first_fault_field(const std::string& summary, const std::string& key) {
  const auto f = summary.find("\"faults\"");
  if (f == std::string::npos) return "";
  const auto k = summary.find("\"" + key + "\"", f);
  if (k == std::string::npos) return "";
  const auto colon = summary.find(':', k);
  const auto end = summary.find_first_of(",\n}", colon);
  std::string v = summary.substr(colon + 1, end - colon - 1);
  v.erase(0, v.find_first_not_of(' '));
  return v;
}

// Rows of events.csv as "t,kind,detail" (without the wall-clock column, its last).
std::vector<std::string> events_without_wall(const std::string& dir) { return rows_without_loop_us(dir + "/events.csv"); }

// One column of telemetry.csv by header name.
std::vector<std::string> column(const std::string& dir, const std::string& name) {
  std::ifstream f(dir + "/telemetry.csv");
  std::string line;
  std::getline(f, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  const auto idx = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> out;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string c;
    for (long i = 0; i <= idx && std::getline(ls, c, ','); ++i) {
    }
    out.push_back(c);
  }
  return out;
}

void expect_same_run(const std::string& dds_dir, const std::string& inp_dir, std::size_t rows) {
  const auto a = rows_without_loop_us(dds_dir + "/telemetry.csv");
  const auto b = rows_without_loop_us(inp_dir + "/telemetry.csv");
  ASSERT_EQ(a.size(), rows + 1);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "first difference at line " << i + 1;
  EXPECT_EQ(events_without_wall(dds_dir), events_without_wall(inp_dir));
}

// Resources of a live process: open files, threads, and mappings of /dev/shm.
struct Footprint {
  long fds = -1, threads = -1, shm_maps = -1;
};
Footprint footprint(pid_t pid) {
  Footprint f;
  const fs::path proc = "/proc/" + std::to_string(pid);
  std::error_code ec;
  f.fds = 0;
  for (auto it = fs::directory_iterator(proc / "fd", ec); !ec && it != fs::directory_iterator(); it.increment(ec)) ++f.fds;
  std::istringstream st(slurp((proc / "status").string()));
  for (std::string line; std::getline(st, line);)
    if (line.rfind("Threads:", 0) == 0) f.threads = std::stol(line.substr(8));
  std::istringstream maps(slurp((proc / "maps").string()));
  f.shm_maps = 0;
  for (std::string line; std::getline(maps, line);) f.shm_maps += line.find("/dev/shm/") != std::string::npos;
  return f;
}

}  // namespace

// A leg killed mid-run and restarted: seen lost, held, back from its initial state, the same run as in-process.
TEST(Faults, KilledAndRestartedLegRunEqualsInProcessRun) {
  const std::vector<std::string> sets{"duration=9", "hold_until=2", "faults=[{at: 4.0, kill: RF, restart_after: 1.0}]"};
  const std::string dds_dir = fresh_dir("fault_dds"), inp_dir = fresh_dir("fault_inproc");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("dds", dds_dir, test_domain(), sets), &log), 0) << log;
  ASSERT_EQ(run(orchestrator_run("inprocess", inp_dir, test_domain(), sets), &log), 0) << log;
  expect_same_run(dds_dir, inp_dir, 9 * 60);

  const auto ev = events_without_wall(dds_dir);
  const std::vector<std::string> faults(ev.end() - 4, ev.end());
  EXPECT_EQ(faults, (std::vector<std::string>{"4.000000,fault_due,leg_RF", "4.000000,leg_lost,RF",
                                              "5.000000,restart_due,leg_RF", "5.000000,leg_rejoined,RF"}));
  const auto inj = rows_without_loop_us(dds_dir + "/injections.csv");  // without the process column
  ASSERT_EQ(inj.size(), 3u) << slurp(dds_dir + "/injections.csv");
  EXPECT_NE(inj[1].find(",kill"), std::string::npos);
  EXPECT_NE(inj[2].find(",restart"), std::string::npos);
  // The leg is counted out from the tick of its kill to the tick before its restart.
  const auto alive = column(dds_dir, "RF_alive");
  ASSERT_EQ(alive.size(), 9u * 60u);
  EXPECT_EQ(alive[239], "1");
  EXPECT_EQ(alive[240], "0");
  EXPECT_EQ(alive[299], "0");
  EXPECT_EQ(alive[300], "1");
  // The analysis measured the detection: at least the 200 ms lease; what it is on a quiet machine is a
  // benchmark figure (docs/distributed.md), not a timed assertion.
  const std::string summary = slurp(dds_dir + "/summary.json");
  const std::string detection = first_fault_field(summary, "detection_ms");
  ASSERT_FALSE(detection.empty() || detection == "null") << summary;
  EXPECT_GE(std::stod(detection), 150.0);
  EXPECT_EQ(first_fault_field(summary, "process"), "\"leg_RF\"");
  std::cout << "RF kill seen lost after " << detection << " ms\n";
}

// Killing the body reflex does not stop the run: the legs go on without reflex input, as in-process.
TEST(Faults, KilledBodyReflexDoesNotStopTheRun) {
  const std::vector<std::string> sets{"duration=6", "hold_until=2", "faults=[{at: 3.0, kill: body_reflex}]"};
  const std::string dds_dir = fresh_dir("reflex_dds"), inp_dir = fresh_dir("reflex_inproc");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("dds", dds_dir, test_domain(), sets), &log), 0) << log;
  ASSERT_EQ(run(orchestrator_run("inprocess", inp_dir, test_domain(), sets), &log), 0) << log;
  expect_same_run(dds_dir, inp_dir, 6 * 60);
  EXPECT_NE(slurp(dds_dir + "/events.csv").find("3.000000,reflex_lost,body_reflex"), std::string::npos);
  // From the tick after the kill no leg has reflex input.
  for (const char* leg : {"RF", "RH", "LF", "LH"}) {
    const auto knee = column(dds_dir, std::string(leg) + "_rfx_knee");
    ASSERT_EQ(knee.size(), 6u * 60u) << leg;
    for (std::size_t n = 181; n < knee.size(); ++n) ASSERT_EQ(std::stod(knee[n]), 0.0) << leg << " tick " << n;
  }
}

// Twenty kills and restarts of one leg in one run: every one is seen and rejoins, and the survivors' open
// files, threads and shared-memory mappings do not grow.
TEST(Faults, TwentyRestartsLeaveNoGrowthInTheSurvivors) {
  std::string faults = "faults=[";
  for (int k = 0; k < 20; ++k)
    faults += (k ? "," : "") + std::string("{at: ") + std::to_string(2.5 + 0.5 * k) + ", kill: RF, restart_after: 0.25}";
  faults += "]";
  const std::string dir = fresh_dir("restarts");
  const Proc orch = start(orchestrator_run("dds", dir, test_domain(), {"duration=13", "hold_until=1", faults}),
                          ::testing::TempDir() + "/restarts.txt");
  const char* survivors[] = {"simulator", "body_reflex", "--leg RH", "--leg LF", "--leg LH"};
  std::map<std::string, Footprint> first, last;
  auto rejoins = [&] {
    const std::string ev = slurp(dir + "/events.csv");
    long n = 0;
    for (auto p = ev.find("leg_rejoined,RF"); p != std::string::npos; p = ev.find("leg_rejoined,RF", p + 1)) ++n;
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + 180s;
  int st = -1;
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(orch.pid, &st, WNOHANG) == orch.pid) break;
    st = -1;
    const long n = rejoins();
    for (const char* s : survivors) {
      const pid_t pid = child_with(orch.pid, s);
      if (pid <= 0) continue;
      const Footprint f = footprint(pid);
      if (f.threads < 0) continue;  // it has just left
      // Just after the 2nd rejoin (discovery caches are warm) and just after the 20th: the same moment of a restart.
      if (n >= 2 && !first.count(s)) first[s] = f;
      if (n >= 20 && !last.count(s)) last[s] = f;
    }
    std::this_thread::sleep_for(20ms);
  }
  if (st == -1) kill_group(orch);
  ASSERT_NE(st, -1) << "the run did not end: " << slurp(orch.out);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << slurp(orch.out);
  // Every restart rejoins before the next kill. A leg may also be seen lost and back between them, when a loaded
  // machine kept it from asserting its liveliness within the 200 ms lease (a lapse is recorded as what it was).
  int restarts = 0, rejoined = 0, lapses = 0;
  bool awaiting = false, faulted = false;
  std::istringstream lines(slurp(dir + "/events.csv"));
  for (std::string line; std::getline(lines, line);) {
    if (line.find(",restart_due,leg_RF") != std::string::npos) {
      ++restarts;
      awaiting = true;
    } else if (line.find(",leg_rejoined,RF") != std::string::npos && awaiting) {
      ++rejoined;
      awaiting = false;
    } else if (line.find(",fault_due,leg_RF") != std::string::npos) {
      EXPECT_FALSE(awaiting) << "restart " << restarts << " did not rejoin before the next kill";
      faulted = true;
    } else if (line.find(",leg_lost,RF") != std::string::npos) {
      if (!faulted) ++lapses;
      faulted = false;
    }
  }
  EXPECT_EQ(restarts, 20) << slurp(dir + "/events.csv");
  EXPECT_EQ(rejoined, 20) << slurp(dir + "/events.csv");
  std::cout << "20 restarts rejoined; " << lapses << " liveliness lapse(s) besides\n";
  EXPECT_EQ(slurp(dir + "/events.csv").find("fault_timeout"), std::string::npos);
  for (const char* s : survivors) {
    ASSERT_TRUE(first.count(s) && last.count(s)) << s << ": not sampled";
    EXPECT_LE(last[s].fds, first[s].fds) << s;
    EXPECT_LE(last[s].threads, first[s].threads) << s;
    EXPECT_LE(last[s].shm_maps, first[s].shm_maps) << s;
    std::cout << s << ": fds " << first[s].fds << " -> " << last[s].fds << ", threads " << first[s].threads << " -> "
              << last[s].threads << ", /dev/shm maps " << first[s].shm_maps << " -> " << last[s].shm_maps << "\n";
  }
}

// The fault experiment, scenarios/fault_leg.yaml as it is (RF killed at 12 s, restarted 2 s later, 30 s): the loss
// is seen, the restarted leg rejoins and the run completes with both in its analysis. Whether the gait is stable
// again after the rejoin, and whether the robot stays up, depend on the locomotion (printed, not asserted: on the
// present body the paper's controller reaches no stable gait to return to; docs/locomotion.md). The detection
// delay is a latency figure, recorded by the run and in docs/distributed.md.
TEST(Faults, FaultLegScenarioSeesTheLossAndTheRejoinAndCompletes) {
  const std::string dir = fresh_dir("fault_leg");
  std::string log;
  ASSERT_EQ(run({kBin + "/orchestrator", "run", kSrc + "/scenarios/fault_leg.yaml", "--out", dir, "--no-figures",
                 "--domain", std::to_string(test_domain())},
                &log),
            0)
      << log;
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_EQ(first_fault_field(summary, "process"), "\"leg_RF\"") << summary;
  const std::string detection = first_fault_field(summary, "detection_ms");
  ASSERT_FALSE(detection.empty() || detection == "null") << summary;
  EXPECT_GE(std::stod(detection), 150.0);
  const std::string rejoin = first_fault_field(summary, "rejoin_t");
  ASSERT_FALSE(rejoin.empty() || rejoin == "null") << summary;
  EXPECT_NEAR(std::stod(rejoin), 14.0, 1e-6);
  const std::string ev = slurp(dir + "/events.csv");
  EXPECT_NE(ev.find("leg_lost,RF"), std::string::npos) << ev;
  EXPECT_NE(ev.find("leg_rejoined,RF"), std::string::npos) << ev;
  std::cout << "RF seen lost after " << detection << " ms; rejoined at " << rejoin << " s; recovered "
            << first_fault_field(summary, "recovered") << ", fell " << first_fault_field(summary, "fell") << "\n";
}

namespace {

// True once pid has exited (gone, or a zombie not yet reaped by whoever adopted it).
bool process_gone(pid_t pid) {
  const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return true;
  const auto close = stat.rfind(')');
  return close != std::string::npos && stat.size() > close + 2 && stat[close + 2] == 'Z';
}

bool wait_gone(const std::vector<pid_t>& pids, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!std::all_of(pids.begin(), pids.end(), process_gone)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// The six processes the orchestrator `orch` started, once every one is there (at most 30 s).
std::vector<pid_t> run_processes(const Proc& orch) {
  std::vector<pid_t> pids;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline) {
    pids.clear();
    for (const char* needle : {"/simulator ", "/body_reflex ", "--leg RF", "--leg RH", "--leg LF", "--leg LH"})
      if (const pid_t p = child_with(orch.pid, needle); p > 0) pids.push_back(p);
    if (pids.size() == 6) break;
    std::this_thread::sleep_for(10ms);
  }
  return pids;
}

// Waits until telemetry.csv in dir has at least `rows` rows (at most 60 s); the number it has.
std::size_t wait_rows(const std::string& dir, std::size_t rows) {
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  std::size_t n = 0;
  while (std::chrono::steady_clock::now() < deadline && (n = rows_without_loop_us(dir + "/telemetry.csv").size()) < rows + 1)
    std::this_thread::sleep_for(10ms);
  return n > 0 ? n - 1 : 0;
}

// Every line of telemetry.csv after the header has the header's number of columns; returns the rows.
std::size_t whole_rows(const std::string& path) {
  std::ifstream f(path);
  std::string header;
  std::getline(f, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  std::size_t rows = 0;
  for (std::string line; std::getline(f, line); ++rows)
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << path << " row " << rows;
  return rows;
}

// Whether the run's domain lock is free again (the orchestrator that held it has gone).
bool domain_lock_free(int domain) {
  const std::string path = "/tmp/neuroloco-domain-" + std::to_string(domain) + ".lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return true;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

}  // namespace

// The simulator killed mid-run: the orchestrator ends the run at once, marks it incomplete in summary.json with the
// reason, keeps every row recorded, and leaves no process, lock or shared-memory file behind (the processes talk
// over UDP alone, and none of them maps one).
TEST(Faults, KilledSimulatorEndsTheRunIncompleteKeepingItsRows) {
  const int domain = test_domain();
  const std::string dir = fresh_dir("sim_killed");
  const Proc orch = start(orchestrator_run("dds", dir, domain, {"duration=120", "hold_until=1"}),
                          ::testing::TempDir() + "/sim_killed.txt");
  const std::vector<pid_t> pids = run_processes(orch);
  ASSERT_EQ(pids.size(), 6u) << slurp(orch.out);
  ASSERT_GE(wait_rows(dir, 120), 120u) << slurp(orch.out);
  for (const pid_t p : pids) EXPECT_EQ(footprint(p).shm_maps, 0) << "pid " << p << " maps a /dev/shm file";
  kill(pids[0], SIGKILL);  // the simulator
  const int st = wait_exit(orch, 30s);
  if (st == -1) kill_group(orch);
  ASSERT_NE(st, -1) << "the orchestrator did not end the run within 30 s of the simulator's death";
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 1) << slurp(orch.out);
  EXPECT_NE(slurp(orch.out).find("simulator was killed by signal 9"), std::string::npos) << slurp(orch.out);
  EXPECT_TRUE(wait_gone(pids, 10s)) << "a process of the run outlived it";
  EXPECT_TRUE(domain_lock_free(domain));
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_NE(summary.find("\"completed\": false"), std::string::npos) << summary;
  EXPECT_NE(summary.find("simulator was killed by signal 9"), std::string::npos) << summary;
  const std::size_t rows = whole_rows(dir + "/telemetry.csv");
  EXPECT_GE(rows, 120u);
  EXPECT_NE(summary.find("\"ticks\": " + std::to_string(rows)), std::string::npos) << summary;
}

// The orchestrator killed with SIGKILL (nothing of its own runs after it): every process it started exits
// within a bounded time (each asked the kernel to be told of its parent's death), and the next run on the same
// machine and domain starts cleanly and completes.
TEST(Faults, KilledOrchestratorTakesItsProcessesWithItAndTheNextRunIsClean) {
  const int domain = test_domain();
  const std::string dir = fresh_dir("orch_killed");
  const Proc orch = start(orchestrator_run("dds", dir, domain, {"duration=120", "hold_until=1"}),
                          ::testing::TempDir() + "/orch_killed.txt");
  const std::vector<pid_t> pids = run_processes(orch);
  ASSERT_EQ(pids.size(), 6u) << slurp(orch.out);
  ASSERT_GE(wait_rows(dir, 60), 60u) << slurp(orch.out);
  kill(orch.pid, SIGKILL);
  int st = 0;
  waitpid(orch.pid, &st, 0);
  EXPECT_TRUE(wait_gone(pids, 10s)) << "a process of the run outlived its orchestrator by 10 s";
  EXPECT_GE(whole_rows(dir + "/telemetry.csv"), 60u);
  std::string log;
  const std::string next = fresh_dir("after_orch_killed");
  ASSERT_EQ(run(orchestrator_run("dds", next, domain, {"duration=3", "hold_until=1"}), &log), 0) << log;
  EXPECT_EQ(whole_rows(next + "/telemetry.csv"), 180u);
}

// A second controller of one leg joining a running run (started by hand, or by a compose mistake): the simulator
// refuses its commands and records it; the leg's own controller goes on alone, so the run equals the
// in-process run value for value. The run is secured (the default), and the second controller holds the leg's
// own identity, as a second copy of its container would; it discovers as the run's processes do.
TEST(Faults, ASecondControllerOfALegIsRefusedAndRecorded) {
  const int domain = test_domain();
  const std::vector<std::string> sets{"duration=120", "hold_until=1"};
  const std::string dir = fresh_dir("dup_dds"), inp = fresh_dir("dup_inproc");
  const Proc orch = start(orchestrator_run("dds", dir, domain, sets), ::testing::TempDir() + "/dup_orch.txt");
  ASSERT_GE(wait_rows(dir, 100), 100u) << slurp(orch.out);
  const Proc dup = start({"/usr/bin/env", "NEUROLOCO_SECURITY_DIR=" + fs::path(kBin).parent_path().string() + "/security",
                          "NEUROLOCO_DISCOVERY=loopback", kBin + "/leg_controller", "--leg", "RF", "--domain",
                          std::to_string(domain)},
                         ::testing::TempDir() + "/dup_leg.txt");
  const bool seen = wait_for_text(dir + "/events.csv", ",duplicate_controller,RF", 60s);
  const int st = wait_exit(orch, 5min);
  if (st == -1) kill_group(orch);
  const int dst = wait_exit(dup, 10s);  // it joined the run, and leaves on its STOP
  if (dst == -1) kill_group(dup);
  ASSERT_TRUE(seen) << "no duplicate_controller event: " << slurp(dir + "/events.csv") << slurp(dup.out);
  ASSERT_TRUE(st != -1 && WIFEXITED(st) && WEXITSTATUS(st) == 0) << slurp(orch.out);
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_GT(json_number(summary, "foreign"), 0) << summary;  // NaN if absent fails too
  std::string log;
  ASSERT_EQ(run(orchestrator_run("inprocess", inp, domain, sets), &log), 0) << log;
  const auto a = rows_without_loop_us(dir + "/telemetry.csv"), b = rows_without_loop_us(inp + "/telemetry.csv");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "first difference at line " << i + 1;
}

// The disk fills while the telemetry is written (a 256 KiB file system of the test's own, in a mount namespace):
// the run ends with a clear error and a non-zero exit, and telemetry.csv holds whole rows only, in-process and over
// DDS. Skipped where the test may not make a mount namespace.
TEST(Faults, AFullDiskEndsTheRunWithAClearErrorAndWholeRows) {
  const std::string probe = fresh_dir("mount_probe");
  fs::create_directories(probe);
  if (run({"/usr/bin/unshare", "-m", "/bin/sh", "-c", "mount -t tmpfs -o size=64k nl '" + probe + "'"}) != 0)
    GTEST_SKIP() << "cannot mount a file system of the test's own in a mount namespace here (unshare -m)";
  for (const char* mode : {"inprocess", "dds"}) {
    const std::string small = fresh_dir(std::string("full_") + mode), kept = fresh_dir(std::string("kept_") + mode);
    fs::create_directories(small);
    fs::create_directories(kept);
    const auto argv = orchestrator_run(mode, small + "/run", test_domain(), {"duration=120", "hold_until=1"});
    std::string cmd;
    for (const auto& a : argv) cmd += "'" + a + "' ";
    // In the namespace: the small file system, the run on it, then what it left copied out before it goes.
    const std::string script = "mount -t tmpfs -o size=256k nl '" + small + "' || exit 99; " + cmd + "> '" + kept +
                               "/out.txt' 2>&1; echo $? > '" + kept + "/rc'; cp '" + small + "/run/telemetry.csv' '" +
                               kept + "/'; cd '" + small + "/run' && for f in *.csv *.json; do wc -c < \"$f\" | "
                               "tr -d ' ' | sed \"s|^|$f |\"; done > '" + kept + "/sizes.txt'; exit 0";
    ASSERT_EQ(run({"/usr/bin/unshare", "-m", "/bin/sh", "-c", script}), 0) << mode;
    const std::string out = slurp(kept + "/out.txt");
    EXPECT_EQ(slurp(kept + "/rc"), "1\n") << mode << ": " << out;
    EXPECT_NE(out.find("cannot write " + small + "/run/"), std::string::npos) << mode << ": " << out;
    EXPECT_NE(out.find(": No space left on device"), std::string::npos) << mode << ": " << out;
    const std::size_t rows = whole_rows(kept + "/telemetry.csv");
    EXPECT_GT(rows, 20u) << mode;
    EXPECT_LT(rows, 120u * 60u) << mode;
    // What the run left beside the telemetry is whole or absent: no empty summary or derived file.
    std::istringstream sizes(slurp(kept + "/sizes.txt"));
    std::size_t files = 0;
    for (std::string name, bytes; sizes >> name >> bytes; ++files) {
      if (name == "gait_phases.csv" || name == "stance.csv" || name == "summary.json") {
        EXPECT_NE(bytes, "0") << mode << ": " << name << " is empty";
      }
    }
    EXPECT_GE(files, 2u) << mode << ": " << slurp(kept + "/sizes.txt");
    std::cout << mode << ": the disk filled after " << rows << " rows\n";
  }
}
