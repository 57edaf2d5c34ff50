// orchestrator: the user's entry point. `orchestrator run SCENARIO.yaml` validates the scenario, runs it
// (distributed over DDS, or in one process) and writes the run directory (docs/architecture.md): scenario.yaml,
// telemetry.csv, events.csv, summary.json and figures/.
#include <CLI/CLI.hpp>

#include <algorithm>

#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <csignal>
#include <sstream>
#include <sys/prctl.h>
#include <sys/wait.h>

#include "analysis/json.hpp"

#include "common/cli.hpp"
#include "common/dds.hpp"
#include "common/process.hpp"
#include "common/security.hpp"
#include "common/stats.hpp"
#include "orchestrator/bench.hpp"
#include "orchestrator/dds_run.hpp"
#include "orchestrator/run_dir.hpp"
#include "run/inprocess.hpp"
#include "scenario/scenario.hpp"
#include "simulator/plant.hpp"

namespace fs = std::filesystem;
using namespace neuroloco;

namespace {

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::gmtime(&now));
  return buf;
}

// The folder of the running executable (the other processes are its siblings in build/bin).
fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

// Claims a DDS domain for this run: an exclusive lock on /tmp/neuroloco-domain-<d>.lock, held until the
// process ends, so that two runs on one machine never share a domain. A given domain is waited for; otherwise the
// first free one of 1..99 from a start derived from the process id (tests use 100..199).
int claim_domain(int requested) {
  auto try_lock = [](int d, bool wait) {
    const std::string path = "/tmp/neuroloco-domain-" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) return false;
    if (::flock(fd, wait ? LOCK_EX : LOCK_EX | LOCK_NB) == 0) return true;  // fd stays open: the lock is held
    ::close(fd);
    return false;
  };
  if (requested >= 0) {
    try_lock(requested, true);
    return requested;
  }
  for (int k = 0; k < 99; ++k) {
    const int d = 1 + static_cast<int>((getpid() + k) % 99);
    if (try_lock(d, false)) return d;
  }
  throw std::runtime_error("no free DDS domain among 1..99 (see /tmp/neuroloco-domain-*.lock)");
}

struct RunOptions {
  std::string scenario;
  std::string mode = "dds";
  std::string timing;
  std::string out;
  std::vector<std::string> sets;
  int domain = -1;
  bool report = true;
  bool attach = false;
  bool quiet = false;  // no headline (benchmarks print their own)
  bool print_scenario = false;  // print the resolved scenario and run nothing
  double discovery_timeout = 20.0;
};

int run_command(const RunOptions& o) {
  std::vector<std::string> sets = o.sets;
  if (!o.timing.empty()) sets.push_back("timing=" + o.timing);
  Scenario s;
  try {
    s = Scenario::load(o.scenario, sets);
    analysis_options(s);  // the analysis's own section, checked before any process starts
    if (o.print_scenario) {
      std::cout << s.to_yaml();
      return 0;
    }
    // The robot as the simulator will build it: a malformed URDF, one without the legs' joints and feet, or plant
    // parameters that cannot hold together are refused here, not by the simulator once its peers have started.
    const sim::Plant plant(s.run.robot, s.plant, s.terrain, s.run.control_rate, s.run.hold_until);
  } catch (const std::exception& e) {
    std::cerr << "orchestrator: bad scenario: " << e.what() << "\n";
    return 2;
  }
  if (o.mode == "inprocess" && o.attach) {
    std::cerr << "orchestrator: --attach records a run of processes started by others; it needs --mode dds\n";
    return 2;
  }
  if (o.mode == "inprocess" && s.run.timing == "realtime") {
    std::cerr << "orchestrator: --mode inprocess runs as fast as it can; realtime timing needs --mode dds\n";
    return 2;
  }
  // DDS Security (security.enabled, on by default; docs/security.md). The folder of $NEUROLOCO_SECURITY_DIR if set,
  // else build/security, which scripts/make_certs.sh makes (or checks) before the run. Attached, the processes were
  // given their certificates by whoever started them, and the orchestrator uses the folder it is given.
  std::string security_dir;
  bool make_certs = false;
  // A process restarted into a running secured run stalled it in Fast DDS 2.9.1 when its participants discovered
  // by multicast (the 20-restart run stopped after the 11th rejoin, no telemetry for 30 s; docs/security.md).
  // Discovery by unicast alone survives it: the processes this orchestrator starts discover over the loopback
  // (6 of 6 such runs, 20 rejoins each), and the containers of docker/compose.yaml by unicast to the service
  // names, as this orchestrator's own $NEUROLOCO_DISCOVERY then says. An attached scenario that restarts a
  // process with the orchestrator on Fast DDS's default discovery runs unsecured, and says so.
  const bool restarts = std::any_of(s.faults.begin(), s.faults.end(), [](const Fault& f) { return f.restarts(); });
  if (o.mode == "dds" && s.security.enabled && restarts && o.attach &&
      neuroloco::dds::discovery_from_env().kind == neuroloco::dds::Discovery::Kind::kDefault) {
    std::cerr << "orchestrator: this attached scenario restarts a process, which DDS Security in Fast DDS 2.9.1 "
                 "survived only with discovery by unicast alone (docs/security.md; " << neuroloco::dds::kDiscoveryVariable
              << " is not set here): the run is not secured (recorded as security.enabled: false)\n";
    s.security.enabled = false;
  }
  if (o.mode == "dds" && s.security.enabled) {
    security_dir = neuroloco::dds::security_dir_from_env();
    if (o.attach && security_dir.empty()) {
      std::cerr << "orchestrator: --attach without " << neuroloco::dds::kSecurityDirVariable
                << ": this run is not secured (recorded as security.enabled: false); docker/compose_run.sh hands "
                   "every container its certificates\n";
      s.security.enabled = false;
    } else if (security_dir.empty()) {
      security_dir = (bin_dir().parent_path() / "security").string();
      make_certs = true;
    }
  }
  const std::string dir = o.out.empty() ? "runs/" + s.run.name + "-" + o.mode + "-" + utc_stamp() : o.out;
  try {
    RunDirectory rd(dir, s, o.mode);
    const bool tty = isatty(STDERR_FILENO);
    Progress progress(tty, s.run.duration);
    RunOutcome outcome;
    if (o.mode == "inprocess") {
      RunSinks sinks;
      sinks.row = [&](const TelemetryRecord& r) { rd.add_row(r); };
      sinks.event = [&](double t, const std::string& k, const std::string& d) { rd.add_event(t, k, d, wall_ns()); };
      sinks.progress = [&](double t) { progress.show(t); };
      try {
        outcome.timing = run_inprocess(s, sinks);
        outcome.completed = true;
      } catch (const std::runtime_error& e) {  // the run directory cannot be written (the disk full): the run ends
        outcome.failure = e.what();
      }
    } else {
      DdsRunOptions d;
      d.bin_dir = bin_dir().string();
      // Attached, the domain is the one the others were started on ($NEUROLOCO_DOMAIN in docker/compose.yaml).
      d.domain = o.attach ? (o.domain >= 0 ? o.domain : neuroloco::dds::default_domain()) : claim_domain(o.domain);
      if (const std::string w = neuroloco::dds::ephemeral_port_warning(d.domain); !w.empty())
        std::cerr << "orchestrator: warning: " << w << "\n";
      d.attach = o.attach;
      d.discovery_timeout_s = o.discovery_timeout;
      d.security_dir = security_dir;
      d.make_certs = make_certs;
      outcome = run_dds(s, d, rd, progress);
    }
    progress.done();
    rd.finish(outcome);
    if (!o.quiet) std::cout << "orchestrator: run directory " << dir << "\n";
    if (o.report) {
      rd.draw_figures(bin_dir().string());
      const fs::path page = fs::path(dir) / "replay.html";
      if (!o.quiet && fs::exists(page)) std::cout << "orchestrator: 3-D replay " << fs::absolute(page).string() << "\n";
    }
    if (!outcome.completed) {
      std::cerr << "orchestrator: the run did not complete: " << outcome.failure << "\n";
      return 1;
    }
    if (!rd.analysis_error().empty()) {
      std::cerr << "orchestrator: the analysis of " << dir << " failed: " << rd.analysis_error() << "\n";
      return 1;
    }
    if (!o.quiet) std::cout << rd.headline() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "orchestrator: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// `orchestrator bench rate`: the highest control rate at which a realtime run of the flat scenario has no late
// command. The rate starts at `start` Hz and doubles until a run has late commands, then the interval between the
// last clean rate and the first late one is halved `steps` times. With `load`, a competing process keeps one core
// busy throughout (a spinning child, killed at the end).
int bench_rate(double duration, double start, int steps, bool load) {
  pid_t spinner = -1;
  if (load) {
    spinner = ::fork();
    if (spinner == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      reset_to_normal_scheduling();  // the load competes as an ordinary process, whatever --rt-priority says
      for (volatile unsigned long i = 0;; i = i + 1) {
      }
    }
  }
  char tmpl[] = "/tmp/neuroloco_rate_XXXXXX";
  const char* tmp = mkdtemp(tmpl);
  if (!tmp) return 1;
  std::printf("realtime runs of scenarios/flat.yaml, %.0f s each%s:\n", duration,
              load ? ", with a process spinning on one core" : "");
  std::printf("  %8s %8s %8s %10s %10s %10s\n", "rate Hz", "late", "overruns", "loop p50", "loop p99", "commands");
  // Late commands of a run at `rate`, or -1 if the run failed.
  auto probe = [&](double rate) -> long {
    RunOptions ro;
    ro.scenario = (fs::path(NEUROLOCO_SOURCE_DIR) / "scenarios" / "flat.yaml").string();
    ro.out = std::string(tmp) + "/r" + std::to_string(static_cast<long>(rate));
    ro.sets = {"duration=" + std::to_string(duration), "hold_until=" + std::to_string(std::min(4.0, duration / 2)),
               "timing=realtime", "control_rate=" + std::to_string(rate)};
    ro.report = false;
    ro.quiet = true;
    if (run_command(ro) != 0) return -1;
    std::ifstream f(ro.out + "/summary.json");
    std::stringstream ss;
    ss << f.rdbuf();
    const analysis::Json t = analysis::Json::parse(ss.str()).at("timing");
    const long late = static_cast<long>(t.at("late_commands").as_number());
    std::printf("  %8.0f %8ld %8.0f %10.0f %10.0f %10.0f\n", rate, late, t.at("overruns").as_number(),
                t.at("loop_us_p50").as_number(), t.at("loop_us_p99").as_number(), 4 * duration * rate);
    std::fflush(stdout);
    fs::remove_all(ro.out);
    return late;
  };
  double good = 0, bad = 0;
  for (double r = start; r <= 2000; r *= 2) {
    const long late = probe(r);
    if (late != 0) {
      bad = r;
      break;
    }
    good = r;
  }
  for (int k = 0; k < steps && good > 0 && bad > 0; ++k) {
    const double mid = std::round((good + bad) / 2);
    if (mid <= good || mid >= bad) break;
    (probe(mid) == 0 ? good : bad) = mid;
  }
  if (spinner > 0) {
    ::kill(spinner, SIGKILL);
    ::waitpid(spinner, nullptr, 0);
  }
  fs::remove_all(tmp);
  if (good == 0)
    std::printf("no rate from %.0f Hz up ran without a late command\n", start);
  else
    std::printf("highest rate without a late command: %.0f Hz%s\n", good,
                bad > 0 ? (" (late commands at " + std::to_string(static_cast<long>(bad)) + " Hz)").c_str()
                        : " (the highest tried)");
  return 0;
}

// `orchestrator bench security`: what DDS Security costs. Lockstep runs of the flat scenario, secured and not,
// alternating (so that both see the same machine), and their tick (loop_us p50, p99), real-time factor and start-up
// side by side with the ratios of the medians (docs/performance.md).
int bench_security(double duration, int runs) {
  char tmpl[] = "/tmp/neuroloco_security_XXXXXX";
  const char* tmp = mkdtemp(tmpl);
  if (!tmp) return 1;
  std::printf("lockstep runs of scenarios/flat.yaml, %.0f s simulated each, security on and off alternating:\n", duration);
  std::printf("  %-9s %4s %12s %12s %8s %10s\n", "security", "run", "loop p50 us", "loop p99 us", "rtf", "startup s");
  std::map<bool, std::vector<double>> p50, p99, rtf, startup;
  for (int k = 0; k < runs; ++k)
    for (const bool on : {true, false}) {
      RunOptions ro;
      ro.scenario = (fs::path(NEUROLOCO_SOURCE_DIR) / "scenarios" / "flat.yaml").string();
      ro.out = std::string(tmp) + "/r" + std::to_string(k) + (on ? "on" : "off");
      ro.sets = {"duration=" + std::to_string(duration), "hold_until=" + std::to_string(std::min(4.0, duration / 2)),
                 "timing=lockstep", std::string("security.enabled=") + (on ? "true" : "false")};
      ro.report = false;
      ro.quiet = true;
      if (run_command(ro) != 0) {
        std::printf("  %-9s %4d   the run failed\n", on ? "on" : "off", k + 1);
        continue;
      }
      std::ifstream f(ro.out + "/summary.json");
      std::stringstream ss;
      ss << f.rdbuf();
      const analysis::Json t = analysis::Json::parse(ss.str()).at("timing");
      p50[on].push_back(t.at("loop_us_p50").as_number());
      p99[on].push_back(t.at("loop_us_p99").as_number());
      rtf[on].push_back(t.at("rtf").as_number());
      startup[on].push_back(t.at("startup_s").as_number());
      std::printf("  %-9s %4d %12.0f %12.0f %8.2f %10.2f\n", on ? "on" : "off", k + 1, p50[on].back(), p99[on].back(),
                  rtf[on].back(), startup[on].back());
      std::fflush(stdout);
      fs::remove_all(ro.out);
    }
  fs::remove_all(tmp);
  auto median = [](const std::vector<double>& v) { return percentile(v, 50); };  // NaN for no runs
  std::printf("  %-14s %12.0f %12.0f %8.2f %10.2f\n", "median on", median(p50[true]), median(p99[true]), median(rtf[true]),
              median(startup[true]));
  std::printf("  %-14s %12.0f %12.0f %8.2f %10.2f\n", "median off", median(p50[false]), median(p99[false]),
              median(rtf[false]), median(startup[false]));
  std::printf("  %-14s %12.2f %12.2f %8.2f %10.2f\n", "on / off", median(p50[true]) / median(p50[false]),
              median(p99[true]) / median(p99[false]), median(rtf[true]) / median(rtf[false]),
              median(startup[true]) / median(startup[false]));
  return p50[true].empty() || p50[false].empty() ? 1 : 0;
}

// Replaces this process by a product script (argv: the interpreter, the script, its arguments); returns 1 if it
// cannot.
int exec_python(std::vector<std::string> argv) {
  std::vector<char*> a;
  for (auto& s : argv) a.push_back(s.data());
  a.push_back(nullptr);
  execv(a[0], a.data());
  std::cerr << "orchestrator: cannot run " << argv[0] << " " << argv[1] << ": " << std::strerror(errno) << "\n";
  return 1;
}

// `orchestrator report RUN_DIR...`: the figures, one-page report and 3-D replay page of runs (tools/report.py, which
// redoes the analysis with analyze_run when it is missing or stale); with video, each page rendered to an MP4 too.
int report_command(const std::vector<std::string>& dirs, const std::string& out, bool video) {
  const fs::path script = fs::path(NEUROLOCO_SOURCE_DIR) / "tools" / "report.py";
  std::vector<std::string> argv{"/usr/bin/python3", script.string(), "--analyzer", (bin_dir() / "analyze_run").string()};
  if (!out.empty()) argv.insert(argv.end(), {"--out", out});
  if (video) argv.push_back("--video");
  argv.insert(argv.end(), dirs.begin(), dirs.end());
  return exec_python(argv);
}

// `orchestrator sweep SWEEP.yaml`: many runs of a scenario on Dask distributed, tabulated (tools/sweep.py, which runs
// each as `orchestrator run` on a worker; docs/sweeps.md).
int sweep_command(const std::string& file, int workers, const std::string& scheduler, const std::string& out) {
  const fs::path script = fs::path(NEUROLOCO_SOURCE_DIR) / "tools" / "sweep.py";
  std::vector<std::string> argv{"/usr/bin/python3", script.string(), file, "--orchestrator",
                                (bin_dir() / "orchestrator").string()};
  if (workers > 0) argv.insert(argv.end(), {"--workers", std::to_string(workers)});
  if (!scheduler.empty()) argv.insert(argv.end(), {"--scheduler", scheduler});
  if (!out.empty()) argv.insert(argv.end(), {"--out", out});
  return exec_python(argv);
}

// `orchestrator bench all [OPTIONS]`: every performance goal beside its measured value (tools/bench_all.py, which
// runs the other benchmarks as commands of this orchestrator; docs/performance.md).
int bench_all_command(const std::vector<std::string>& args) {
  const fs::path script = fs::path(NEUROLOCO_SOURCE_DIR) / "tools" / "bench_all.py";
  std::vector<std::string> argv{"/usr/bin/python3", script.string(), "--orchestrator", (bin_dir() / "orchestrator").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return exec_python(argv);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs the quadruped's neural control experiments and records them (see README.md)."};
  app.require_subcommand(1);
  RunOptions o;
  auto* run = app.add_subcommand("run", "run a scenario and write its run directory");
  run->add_option("scenario", o.scenario, "scenario file (scenarios/flat.yaml, ...)")->required();
  run->add_option("--mode", o.mode, "dds: six processes over Fast DDS; inprocess: one process, same libraries")
      ->check(CLI::IsMember({"dds", "inprocess"}));
  run->add_option("--timing", o.timing, "override the scenario's timing")->check(CLI::IsMember({"lockstep", "realtime"}));
  run->add_option("--out", o.out, "run directory (default: runs/<name>-<mode>-<UTC time>)");
  run->add_option("--set", o.sets, "override a scenario key, e.g. --set controller.MI=0.08 (repeatable)");
  run->add_option("--domain", o.domain, "DDS domain id (default: one derived from this process's id)")
      ->check(CLI::Range(0, 232));
  run->add_option("--discovery-timeout", o.discovery_timeout, "seconds to wait for every process to be discovered")
      ->check(CLI::Range(1.0, 600.0));
  run->add_flag("!--no-figures", o.report, "do not draw the figures");
  run->add_flag("--print-scenario", o.print_scenario,
                "print the scenario as the run would resolve it (every default filled in, the robot's parameter "
                "file and the --set overrides applied: the run directory's scenario.yaml) and run nothing");
  int rt_priority = 0;
  const auto add_rt_priority = [&](CLI::App* sub) {
    sub->add_option("--rt-priority", rt_priority,
                    "run the orchestrator and every process it starts with real-time priority (SCHED_FIFO) N, 1-99; "
                    "needs root or CAP_SYS_NICE (docs/performance.md)")
        ->check(CLI::Range(1, 99));
  };
  add_rt_priority(run);
  run->add_flag("--attach", o.attach,
                "start no process: wait for the six processes started by others (docker-compose), run and record "
                "the scenario, and end the run with STOP; the scenario's faults are then injected from outside "
                "(docker/fault.sh)");
  std::vector<std::string> report_dirs;
  std::string report_out;
  auto* report = app.add_subcommand("report", "draw the figures and one-page report of run directories "
                                              "(several runs: also side by side)");
  report->add_option("run_dirs", report_dirs, "run directories")->required()->check(CLI::ExistingDirectory);
  report->add_option("--out", report_out, "where the side-by-side figures of several runs go (default: the first)");
  bool report_video = false;
  report->add_flag("--video", report_video,
                   "also render each replay page to replay.mp4 (headless chromium and ffmpeg; docs/replay.md)");
  std::string sweep_file, sweep_scheduler, sweep_out;
  int sweep_workers = 0;
  auto* sweep = app.add_subcommand("sweep", "many runs of a scenario over a grid of keys and seeds, on Dask "
                                            "distributed, tabulated in one results.csv (docs/sweeps.md)");
  sweep->add_option("sweep_file", sweep_file, "sweep file (sweeps/flat_mi.yaml, ...)")->required()->check(CLI::ExistingFile);
  sweep->add_option("--workers", sweep_workers, "worker processes of the local cluster (default: one per core)")
      ->check(CLI::Range(1, 1024));
  sweep->add_option("--scheduler", sweep_scheduler,
                    "run on the Dask cluster of this scheduler (tcp://HOST:8786), whose workers share --out");
  sweep->add_option("--out", sweep_out, "the sweep's folder (default: runs/sweep-<name of the sweep file>)");
  auto* bench = app.add_subcommand("bench", "benchmarks of the middleware's part");
  bench->require_subcommand(1);
  BenchOptions b;
  auto* latency = bench->add_subcommand(
      "latency", "round trips of raw UDP, Fast DDS ping-pong (shared memory, UDP) and our lockstep tick, side by side");
  latency->add_option("--samples", b.samples, "round trips per measurement")->check(CLI::Range(100, 1000000));
  double rate_duration = 60, rate_start = 60;
  int rate_steps = 3;
  bool rate_load = false;
  auto* rate = bench->add_subcommand(
      "rate", "the highest control rate at which a realtime run of the flat scenario has no late command");
  rate->add_option("--duration", rate_duration, "simulated (= wall) seconds of each run")->check(CLI::Range(5.0, 600.0));
  rate->add_option("--start", rate_start, "the first rate tried, doubled until late (Hz)")->check(CLI::Range(10.0, 2000.0));
  rate->add_option("--steps", rate_steps, "halvings of the interval after the first late rate")->check(CLI::Range(0, 10));
  rate->add_flag("--load", rate_load, "with a competing process keeping one core busy");
  double security_duration = 20;
  int security_runs = 3;
  auto* security = bench->add_subcommand(
      "security", "what DDS Security costs: lockstep runs secured and not, alternating, tick and real-time factor side by side");
  security->add_option("--duration", security_duration, "simulated seconds of each run")->check(CLI::Range(2.0, 600.0));
  security->add_option("--runs", security_runs, "runs of each kind")->check(CLI::Range(1, 50));
  auto* all = bench->add_subcommand(
      "all", "every performance goal beside its measured value, in one table (tools/bench_all.py; its --help lists "
             "its options: --realtime-duration, --smoke, --doc FILE, ...)");
  all->allow_extras();
  all->prefix_command();
  all->set_help_flag();  // --help goes to the script, which lists its options
  add_rt_priority(latency);
  add_rt_priority(rate);
  add_rt_priority(security);
  std::string echo_transport = "shm";
  int echo_domain = 0;
  auto* echo = app.add_subcommand("bench-echo", "(internal) the echo side of the DDS ping-pong");
  echo->group("");
  echo->add_option("--domain", echo_domain)->required();
  echo->add_option("--transport", echo_transport)->check(CLI::IsMember({"shm", "udp"}));
  // Of an unknown command CLI11 says only that a subcommand is required: name it.
  if (argc > 1 && argv[1][0] != '-') {
    try {
      app.get_subcommand(argv[1]);
    } catch (const CLI::OptionNotFound&) {
      std::cerr << "orchestrator: unknown command '" << argv[1] << "' (run, report, sweep or bench; --help lists them)\n";
      return kUsageError;
    }
  }
  if (const auto rc = neuroloco::parse_command_line(app, argc, argv)) return *rc;
  install_stop_handlers();
  if (rt_priority > 0) {
    try {
      set_fifo_priority(rt_priority);  // inherited by every process started from here on
    } catch (const std::exception& e) {
      std::cerr << "orchestrator: --rt-priority: " << e.what() << "\n";
      return 2;
    }
  }
  if (run->parsed()) return run_command(o);
  if (report->parsed()) return report_command(report_dirs, report_out, report_video);
  if (sweep->parsed()) return sweep_command(sweep_file, sweep_workers, sweep_scheduler, sweep_out);
  if (echo->parsed()) return bench_echo(echo_domain, echo_transport);
  if (rate->parsed()) return bench_rate(rate_duration, rate_start, rate_steps, rate_load);
  if (security->parsed()) return bench_security(security_duration, security_runs);
  if (all->parsed()) return bench_all_command(all->remaining());
  if (latency->parsed()) {
    // Our tick first: a lockstep run of the flat scenario, then the floor measured the same way.
    char tmpl[] = "/tmp/neuroloco_bench_XXXXXX";
    const char* tmp = mkdtemp(tmpl);
    if (!tmp) return 1;
    RunOptions lo;
    lo.scenario = (fs::path(NEUROLOCO_SOURCE_DIR) / "scenarios" / "flat.yaml").string();
    lo.out = std::string(tmp) + "/loop";
    // Unsecured, as the floor's ping-pongs are: `bench security` measures what security adds.
    lo.sets = {"duration=10", "timing=lockstep", "security.enabled=false"};
    lo.report = false;
    if (run_command(lo) != 0) return 1;
    RunOptions in = lo;  // the same scenario in one process: the plant's and the circuits' part of a tick
    in.out = std::string(tmp) + "/inprocess";
    in.mode = "inprocess";
    if (run_command(in) != 0) return 1;
    b.self = (bin_dir() / "orchestrator").string();
    b.domain = claim_domain(-1);
    b.loop_run_dir = lo.out;
    b.inprocess_run_dir = in.out;
    const int rc = bench_latency(b);
    fs::remove_all(tmp);
    return rc;
  }
  return 0;
}
