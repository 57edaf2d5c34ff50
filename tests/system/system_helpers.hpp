// Helpers shared by the system tests: starting the project's executables as child processes, waiting for them,
// and reading what they wrote.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <fcntl.h>
#include <stdexcept>
#include <sys/file.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <initializer_list>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace neuroloco_test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline const std::string kBin = NEUROLOCO_BIN_DIR;
inline const std::string kSrc = NEUROLOCO_SOURCE_DIR;

// A DDS domain of this test process's own, so parallel tests never see each other. The test process claims one
// of three blocks of six domains, 215-220, 221-226 or 227-232, with an exclusive lock on
// /tmp/neuroloco-test-domains-<b>.lock held until it ends (a fourth test process waits for a block); k (0-5) picks
// the k-th domain of its block, for a test that needs more than one.
// The blocks lie above the kernel's ephemeral port range (32768-60999 by default), as the runs' own domains
// (1-99) lie below it: a domain's ports are 7400 + 250 d and the few above it, and those of domains 102-214 can be
// taken at random by any program's socket (each DDS participant opens some). With the tests on 100-199 one test
// of a loop of ten once discovered none of its processes. Derived from the process id alone, two tests once
// shared a domain, and one's intruding participant stopped the other's run. (The orchestrator claims its run's
// domain with a lock of its own, which waits; it does not guard the participants a test makes itself.)
inline constexpr int kTestDomainBlocks = 3, kTestDomainsPerBlock = 6, kFirstTestDomain = 215;
inline int test_domain(int k = 0) {
  static const int base = [] {
    for (int round = 0;; ++round)
      for (int b = 0; b < kTestDomainBlocks; ++b) {
        const std::string path = "/tmp/neuroloco-test-domains-" + std::to_string(b) + ".lock";
        const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (fd < 0) continue;
        if (::flock(fd, round == 0 ? LOCK_EX | LOCK_NB : LOCK_EX) == 0)
          return kFirstTestDomain + kTestDomainsPerBlock * b;  // fd stays open
        ::close(fd);
      }
  }();
  if (k < 0 || k >= kTestDomainsPerBlock)
    throw std::out_of_range("test_domain " + std::to_string(k) + " not in 0.." + std::to_string(kTestDomainsPerBlock - 1));
  return base + k;
}

struct Proc {
  pid_t pid = -1;
  std::string out;  // file with its stdout and stderr
};

// Starts argv in its own process group, output to a file.
inline Proc start(const std::vector<std::string>& argv, const std::string& out) {
  Proc p;
  p.out = out;
  p.pid = fork();
  if (p.pid == 0) {
    setpgid(0, 0);
    FILE* f = std::fopen(out.c_str(), "w");
    dup2(fileno(f), 1);
    dup2(fileno(f), 2);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  return p;
}

// The run's processes for an attached run on `domain`, their output in TempDir()/<name>_<process>.txt: the
// simulator first, then the body reflex and a leg controller for each of `legs`.
inline std::vector<Proc> start_run_processes(const std::string& name, int domain,
                                             std::initializer_list<const char*> legs) {
  const std::string d = std::to_string(domain), at = ::testing::TempDir() + "/" + name;
  std::vector<Proc> procs;
  procs.push_back(start({kBin + "/simulator", "--domain", d}, at + "_sim.txt"));
  procs.push_back(start({kBin + "/body_reflex", "--domain", d}, at + "_br.txt"));
  for (const char* leg : legs)
    procs.push_back(start({kBin + "/leg_controller", "--leg", leg, "--domain", d}, at + "_" + leg + ".txt"));
  return procs;
}

// Waits up to `timeout` for p to exit; returns its waitpid status, or -1 on timeout.
inline int wait_exit(const Proc& p, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (waitpid(p.pid, &st, WNOHANG) == p.pid) return st;
    std::this_thread::sleep_for(5ms);
  }
  return -1;
}

inline void kill_group(const Proc& p) {
  kill(-p.pid, SIGKILL);
  int st;
  waitpid(p.pid, &st, 0);
}

inline std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs a command to completion (up to 5 minutes); returns its exit code and output.
inline int run(const std::vector<std::string>& argv, std::string* output = nullptr) {
  const std::string out = ::testing::TempDir() + "/cmd_" + std::to_string(getpid()) + ".txt";
  const Proc p = start(argv, out);
  const int st = wait_exit(p, std::chrono::minutes(5));
  if (st == -1) kill_group(p);
  if (output) *output = slurp(out);
  return st != -1 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

inline std::vector<std::string> orchestrator_run(const std::string& mode, const std::string& out, int domain,
                                          std::vector<std::string> sets) {
  std::vector<std::string> a{kBin + "/orchestrator", "run", kSrc + "/scenarios/flat.yaml", "--mode", mode, "--out", out,
                             "--no-figures", "--domain", std::to_string(domain)};
  for (const auto& s : sets) a.insert(a.end(), {"--set", s});
  return a;
}

// telemetry.csv without its last column (loop_us, the one wall-clock column).
inline std::vector<std::string> rows_without_loop_us(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> rows;
  for (std::string line; std::getline(f, line);) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

// Waits until the file at `path` contains `needle` (a recorded event, a log line), at most `timeout`; true if it
// does. The bound is for a real hang only: the caller goes on as soon as the text is there.
inline bool wait_for_text(const std::string& path, const std::string& needle, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (slurp(path).find(needle) == std::string::npos) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// Waits until no process of the group `pgid` is left (kill(-pgid, 0) fails), at most `timeout`; true if none is.
inline bool wait_group_gone(pid_t pgid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (kill(-pgid, 0) == 0) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

inline std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("neuroloco_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d.string();
}


// The pid of the child of `parent` whose command line contains `needle` (from /proc), or -1.
inline pid_t child_with(pid_t parent, const std::string& needle) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string stat = slurp(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    std::string state;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    std::string cmd = slurp(e.path() / "cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(needle) != std::string::npos) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}


// A leg or the reflex was seen lost during the run (its 200 ms liveliness lapsed). On a loaded machine that happens
// without any fault, and such a run no longer equals the in-process run, which has no such lapse.
inline bool liveliness_lapsed(const std::string& dir) {
  const std::string ev = slurp(dir + "/events.csv");
  if (ev.find(",leg_lost,") != std::string::npos || ev.find(",reflex_lost,") != std::string::npos) return true;
  // A leg that never matched the body reflex (a secured start-up Fast DDS 2.9.1 left incomplete for that pair)
  // went on without it, and computed its commands without the reflex (summary.json's reflex_missed): the run is
  // then not the in-process one either (docs/security.md).
  const std::string summary = slurp(dir + "/summary.json");
  const auto at = summary.find("\"reflex_missed\": ");
  return at != std::string::npos && std::stol(summary.substr(at + 17)) > 0;
}

// The run never reached tick 0: no telemetry row. On a loaded machine Fast DDS 2.9.1 sometimes leaves a process
// matched but never alive at the simulator's reader, even made again, and the simulator then ends the run before
// tick 0 (docs/distributed.md, "Before READY"); the orchestrator starts such a start-up again, but not the
// processes of an attached run, which a test started itself.
inline bool never_ticked(const std::string& dir) {
  std::ifstream f(dir + "/telemetry.csv");
  std::string line;
  return !std::getline(f, line) || !std::getline(f, line);
}

// The run's telemetry equals the in-process reference, unless a liveliness lapse or a leg without the reflex made
// the run another one (said, not compared).
inline void expect_reference_unless_lapsed(const std::string& dir, const std::vector<std::string>& reference) {
  if (liveliness_lapsed(dir))
    std::cout << "a liveliness lapse or a leg without the reflex (events.csv, summary.json): not compared with the "
                 "in-process run\n";
  else
    EXPECT_EQ(rows_without_loop_us(dir + "/telemetry.csv"), reference);
}


inline // A number after `key` in a JSON text (the first occurrence after `after`), NaN if absent.
double json_number(const std::string& text, const std::string& key, const std::string& after = "") {
  const auto from = after.empty() ? 0 : text.find("\"" + after + "\"");
  const auto k = text.find("\"" + key + "\"", from == std::string::npos ? 0 : from);
  if (k == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + text.find(':', k) + 1, nullptr);
}

}  // namespace neuroloco_test
