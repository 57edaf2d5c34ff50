#include "orchestrator/dds_run.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "common/dds.hpp"
#include "common/impaired_transport.hpp"
#include "common/legs.hpp"
#include "common/process.hpp"
#include "common/security.hpp"
#include "orchestrator/children.hpp"
#include "scenario/telemetry_msg.hpp"

namespace neuroloco {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::vector<std::string>& process_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n{"simulator", "body_reflex"};
    for (const char* L : kLegNames) n.push_back(std::string("leg_") + L);
    return n;
  }();
  return names;
}

namespace {

// Under --rt-priority, each process's real-time priority above the orchestrator's (the recorder's): by default
// none, one flat priority for all, which measured best (docs/performance.md, "Real-time priority"); for such
// measurements NEUROLOCO_FIFO_RAISE="SIMULATOR,BODY_REFLEX,LEGS" raises them, e.g. "2,1,1".
int fifo_raise_of(const std::string& name) {
  static const std::array<int, 3> raise = [] {
    std::array<int, 3> r{0, 0, 0};
    const char* v = std::getenv("NEUROLOCO_FIFO_RAISE");
    if (v && std::sscanf(v, "%d,%d,%d", &r[0], &r[1], &r[2]) != 3) {
      std::fprintf(stderr, "orchestrator: NEUROLOCO_FIFO_RAISE='%s' is not three integers (simulator,body_reflex,legs): "
                           "ignored\n", v);
      r = {0, 0, 0};
    }
    return r;
  }();
  return name == "simulator" ? raise[0] : name == "body_reflex" ? raise[1] : raise[2];
}

// Wall time without a telemetry row after which a running run counts as stalled.
constexpr double kStallTimeout_s = 30.0;
// Start-ups (see the discovery loop of run_dds): attempts in all, secured and not, and the wait of each but the
// last.
constexpr int kSecuredStartAttempts = 5;
constexpr int kStartAttempts = 3;
constexpr double kStartAttempt_s = 10.0;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const char* state_name(std::uint8_t state) {
  switch (state) {
    case msg::STATUS_STARTING: return "STARTING";
    case msg::STATUS_READY: return "READY";
    case msg::STATUS_RUNNING: return "RUNNING";
    case msg::STATUS_FINISHED: return "FINISHED";
    case msg::STATUS_FAILED: return "FAILED";
    case msg::STATUS_STOPPED: return "STOPPED";
  }
  return "unknown";
}

// The last status each process reported, for a run that stalls: "simulator RUNNING, leg_RF READY, ...", with
// "none" for a process that reported nothing.
std::string last_statuses(const std::map<std::string, std::string>& last) {
  std::string out;
  for (const auto& name : process_names()) {
    const auto it = last.find(name);
    out += (out.empty() ? "" : ", ") + name + " " + (it == last.end() ? "none" : it->second);
  }
  return out;
}

std::uint64_t fresh_run_id() {
  std::random_device rd;
  std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(getpid());
  return id == 0 ? 1 : id;
}

struct Recorder {
  dds::Node node;
  dds::fdds::DataWriter* control;
  dds::fdds::DataReader* status;
  dds::fdds::DataReader* telemetry;
  dds::fdds::DataReader* events;
  dds::fdds::WaitSet ws;

  Recorder(int domain, const std::string& security_dir, const std::optional<dds::Discovery>& discovery)
      : node("orchestrator", domain, dds::Transport::kDefault, security_dir, discovery),
        control(node.writer(node.topic<msg::RunControlPubSubType>(dds::kControlTopic), dds::Role::kControl)),
        status(node.reader(node.topic<msg::ProcessStatusPubSubType>(dds::kStatusTopic), dds::Role::kControl)),
        telemetry(node.reader(node.topic<msg::TelemetryRowPubSubType>(dds::kTelemetryTopic), dds::Role::kRecord)),
        events(node.reader(node.topic<msg::RunEventPubSubType>(dds::kEventTopic), dds::Role::kRecord)) {
    // Telemetry is not waited on: the recorder takes it in batches every wake-up (at most 10 ms apart), so
    // that it does not wake on every tick and take a core from the control loop.
    dds::attach_data_available(ws, status);
    dds::attach_data_available(ws, events);
  }

  void send(std::uint64_t run, std::uint8_t command, const std::string& scenario) {
    msg::RunControl c;
    c.run(run);
    c.command(command);
    c.scenario(scenario);
    control->write(&c);
  }
};

std::string failed_child(const Child& c) {
  return c.name + " " + describe_exit(c) + "; the end of its log (" + c.log + "):\n" + log_tail(c, 8);
}

// After STOP: waits up to 3 s for each process to confirm it has left the run; returns those that did not.
std::string wait_stopped(Recorder& rec, std::uint64_t run) {
  std::map<std::string, bool> stopped;
  const auto t_stop = Clock::now();
  while (seconds_since(t_stop) < 3.0 && stopped.size() < process_names().size()) {
    msg::ProcessStatus st;
    while (dds::take_one(rec.status, st))
      if (st.state() == msg::STATUS_STOPPED && st.run() == run) stopped[st.name()] = true;
    dds::wait_for_data(rec.ws, 20ms);
  }
  std::string missing;
  for (const auto& name : process_names())
    if (!stopped[name]) missing += (missing.empty() ? "" : ", ") + name;
  return missing;
}

// Stops the children however run_dds leaves (a no-op for those already reaped).
struct ChildrenGuard {
  std::vector<Child>& children;
  ~ChildrenGuard() { stop_all(children, 2.0); }
};

}  // namespace

void make_certificates(const std::string& dir, const std::string& log) {
  const std::string script = (fs::path(NEUROLOCO_SOURCE_DIR) / "scripts" / "make_certs.sh").string();
  Child c = spawn("make_certs", {"/bin/bash", script, dir}, log);
  int st = 0;
  while (::waitpid(c.pid, &st, 0) < 0 && errno == EINTR) {
  }
  c.exited = true;
  c.status = st;
  if (!(WIFEXITED(st) && WEXITSTATUS(st) == 0))
    throw std::runtime_error("cannot make the DDS Security certificates in " + dir + ": " + script + " " +
                             describe_exit(c) + ":\n" + log_tail(c, 8));
}

RunOutcome run_dds(const Scenario& s, const DdsRunOptions& o, RunDirectory& rd, Progress& progress) {
  RunOutcome out;
  const auto t0 = Clock::now();

  const fs::path logs = fs::path(rd.dir()) / "logs";
  fs::create_directories(logs);
  const std::string domain = std::to_string(o.domain);
  std::vector<Child> children;
  ChildrenGuard guard{children};
  std::map<std::string, std::vector<std::string>> argv_of;  // to start a killed process again
  std::map<std::string, int> starts;
  // DDS Security: each process takes its own identity from the run's certificate folder (none: not secured, even
  // if the orchestrator's own environment names a folder).
  // Secured, the processes this orchestrator starts (and its own participant) discover one another over the
  // loopback alone (common/dds.hpp, Discovery); unsecured, by Fast DDS's default. Attached, they run elsewhere and
  // were given their discovery by whoever started them ($NEUROLOCO_DISCOVERY, docker/compose.yaml): the recorder
  // takes it from its own environment.
  std::optional<dds::Discovery> discovery;
  if (!o.attach) {
    discovery.emplace();
    if (!o.security_dir.empty()) discovery->kind = dds::Discovery::Kind::kLoopback;
  }
  std::vector<std::string> env{std::string(dds::kSecurityDirVariable) + "=" + o.security_dir,
                               std::string(dds::kDiscoveryVariable) + "=" + (discovery ? dds::to_string(*discovery) : "")};
  if (!o.security_dir.empty() && o.make_certs) {
    try {
      make_certificates(o.security_dir, (logs / "make_certs.log").string());
    } catch (const std::exception& e) {
      out.failure = e.what();
      return out;
    }
  }
  // Impaired links (scenario key impair): both ends of every leg's link, the legs and the simulator, send through
  // the impaired transport; the body reflex and the recorder do not.
  std::vector<std::string> impaired_env = env;
  if (!s.run.impair.empty()) {
    try {
      (void)dds::parse_impairment(s.run.impair);
    } catch (const std::invalid_argument& e) {
      out.failure = "impair = '" + s.run.impair + "': " + e.what();
      return out;
    }
    impaired_env = env;
    impaired_env.insert(impaired_env.end(), {"NEUROLOCO_TRANSPORT=impaired", "NEUROLOCO_IMPAIR=" + s.run.impair});
  }
  auto start = [&](const std::string& name) {
    const int k = ++starts[name];
    const std::string log = name + (k == 1 ? "" : "." + std::to_string(k)) + ".log";
    const bool impaired = name != "body_reflex";
    children.push_back(
        spawn(name, argv_of.at(name), (logs / log).string(), impaired ? impaired_env : env, fifo_raise_of(name)));
  };
  auto fail = [&](const std::string& why) {  // the guard stops the children on the way out
    out.failure = why;
    return out;
  };
  for (const auto& name : process_names()) {
    const std::string exe = name.rfind("leg_", 0) == 0 ? "leg_controller" : name;
    argv_of[name] = {(fs::path(o.bin_dir) / exe).string(), "--domain", domain};
    if (exe == "leg_controller") argv_of[name].insert(argv_of[name].end(), {"--leg", name.substr(4)});
  }
  if (o.attach && !s.run.impair.empty())
    std::fprintf(stderr, "orchestrator: impair = '%s' is recorded but not applied here: attached, the processes were "
                         "started elsewhere and are impaired only if they run with NEUROLOCO_TRANSPORT=impaired and "
                         "NEUROLOCO_IMPAIR (docker/run.sh starts the containers so)\n",
                 s.run.impair.c_str());
  try {
    if (!o.attach)
      for (const auto& name : process_names()) start(name);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  // The recorder's participant comes after the children, so that they inherit none of its sockets. It is deleted
  // first at the end, before the processes leave (dds::linger_until_unmatched).
  std::optional<Recorder> recorder;
  try {
    recorder.emplace(o.domain, o.security_dir, discovery);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  Recorder& rec = *recorder;
  // Statuses count only from this run's own children (not from another run's processes on the domain);
  // attached, from any process of the right name.
  std::map<std::string, int> pid_of;
  for (const auto& c : children) pid_of[c.name] = static_cast<int>(c.pid);
  auto ours = [&](const msg::ProcessStatus& st) {
    if (o.attach) return std::find(process_names().begin(), process_names().end(), st.name()) != process_names().end();
    const auto it = pid_of.find(st.name());
    return it != pid_of.end() && it->second == st.pid();
  };
  // A fault the simulator announces: the process is killed now, or started afresh (attached: docker/fault.sh).
  auto inject = [&](const std::string& kind, const std::string& name) {
    if (o.attach || !argv_of.count(name)) return;
    auto it = std::find_if(children.begin(), children.end(),
                           [&](const Child& c) { return c.name == name && !c.exited; });
    if (kind == "fault_due" && it != children.end()) {
      rd.add_injection(wall_ns(), "kill", name);
      kill_now(*it);
      children.erase(it);
    } else if (kind == "restart_due" && it == children.end()) {
      rd.add_injection(wall_ns(), "restart", name);
      start(name);
      pid_of[name] = static_cast<int>(children.back().pid);
    }
  };

  // Discovery: every process reports READY once it has matched the peers it talks to.
  // A start-up that has not come together within kStartAttempt_s (or whose child died before the run) is started
  // again, every process and the recorder afresh, up to kSecuredStartAttempts times in all when secured and
  // kStartAttempts otherwise. With DDS Security, Fast DDS 2.9.1 left 1 start-up in 6 of this system incomplete on
  // a quiet machine, and up to 1 in 3 on a loaded one (a pair of participants never matched, however long we
  // waited; or an assertion in StatelessWriter::matched_reader_add aborted a process; docs/security.md). Without
  // it, 4 of 160 start-ups with every process on one core (`taskset -c 0`; all 4 in the first 60) left one leg
  // never ready for 20 s: its reader of the body reflex's liveliness never matched the writer or never saw it
  // alive, and in the 2 runs where the leg made that reader again 3 times the new readers fared no better
  // (docs/distributed.md, "Before tick 0"). Nothing has run yet, so a fresh start changes
  // nothing of the run. Attached, the processes are not ours to restart.
  const int attempts = o.attach ? 1 : !o.security_dir.empty() ? kSecuredStartAttempts : kStartAttempts;
  int attempt = 1;
  auto t_attempt = Clock::now();
  std::map<std::string, bool> ready;
  for (const auto& name : process_names()) ready[name] = false;
  std::map<std::string, std::string> last_status;  // of each process, as state name and run: for a stall
  // START goes to the six processes' run control readers. Attached, the processes were READY before this process
  // existed, and one could see its status writer well before its run control reader matched the START's writer:
  // a run once stalled before tick 0 with the simulator and two legs never having started it (the other three
  // had). So the START waits for every process's reader to be matched as well.
  // The start-up ends with tick 0's telemetry row: once every process is READY the START is sent, and the
  // simulator then waits (up to 10 s) for every process to be RUNNING and alive at its readers before tick 0. A
  // start-up whose simulator fails there (a process RUNNING but never alive at the simulator's reader, even made
  // again: seen once in a suite run, unsecured) is made again too, since nothing has run yet.
  const int processes = static_cast<int>(process_names().size());
  std::uint64_t run = 0;  // of the START sent in this attempt, 0 before
  auto t_start = Clock::now();
  while (true) {
    std::string why;
    msg::ProcessStatus st;
    while (dds::take_one(rec.status, st))
      if (ours(st)) {
        if (st.state() >= msg::STATUS_READY) ready[st.name()] = true;
        last_status[st.name()] = state_name(st.state());
        if (run != 0 && st.run() == run && st.state() == msg::STATUS_FAILED && why.empty())
          why = st.name() + " failed: " + st.detail();
      }
    if (run != 0 && why.empty()) {
      if (rec.telemetry->get_unread_count() > 0) break;  // tick 0's row (taken by the loop below)
      if (seconds_since(t_start) > kStallTimeout_s)
        why = "no telemetry for " + std::to_string(static_cast<int>(kStallTimeout_s)) + " s after the START";
    }
    std::string missing;
    for (const auto& [name, ok] : ready)
      if (!ok) missing += (missing.empty() ? "" : ", ") + name;
    const int control_readers = dds::matched_readers(rec.control);
    if (run == 0 && missing.empty() && dds::matched_writers(rec.telemetry) > 0 && control_readers >= processes) {
      run = fresh_run_id();
      rec.send(run, msg::CONTROL_START, s.to_yaml());
      t_start = Clock::now();
      continue;
    }
    if (stop_requested()) return fail("interrupted while waiting for the processes");
    const double window = attempt < attempts ? std::min(o.discovery_timeout_s, kStartAttempt_s) : o.discovery_timeout_s;
    if (!why.empty()) {
      // the simulator's failure before tick 0, or no tick 0 at all
    } else if (Child* c = reap(children)) {
      why = failed_child(*c);
    } else if (run == 0 && seconds_since(t_attempt) > window) {
      why = "these processes were not discovered and ready within " + std::to_string(window) + " s: " +
            (!missing.empty()                              ? missing
             : dds::matched_writers(rec.telemetry) == 0 ? std::string("the simulator's telemetry writer")
                                                          : "the run control's readers (" + std::to_string(control_readers) +
                                                                " of " + std::to_string(processes) + " matched)") +
            " (logs in " + logs.string() + ")";
    }
    if (!why.empty()) {
      if (attempt >= attempts) return fail(attempts > 1 ? "start-up attempt " + std::to_string(attempt) + " of " +
                                                              std::to_string(attempts) + ": " + why
                                                        : why);
      std::fprintf(stderr, "orchestrator: start-up attempt %d of %d failed (%s); starting every process again\n",
                   attempt, attempts, why.substr(0, why.find('\n')).c_str());
      if (run != 0) rec.send(run, msg::CONTROL_STOP, "");
      run = 0;
      recorder.reset();  // first, as at the end of a run
      stop_all(children, 2.0);
      children.clear();
      try {
        for (const auto& name : process_names()) start(name);
        recorder.emplace(o.domain, o.security_dir, discovery);
      } catch (const std::exception& e) {
        return fail(e.what());
      }
      pid_of.clear();
      for (const auto& c : children) pid_of[c.name] = static_cast<int>(c.pid);
      for (auto& [name, ok] : ready) ok = false;
      ++attempt;
      t_attempt = Clock::now();
      continue;
    }
    dds::wait_for_data(rec.ws, 20ms);
  }

  // However the run ends, its processes are told (attached, nobody else would stop them).
  struct StopOnExit {
    std::optional<Recorder>& rec;
    std::uint64_t run;
    ~StopOnExit() {
      if (rec) rec->send(run, msg::CONTROL_STOP, "");
    }
  } stop_on_exit{recorder, run};
  out.timing.startup_s = seconds_since(t0);
  const auto t_run = Clock::now();
  const long ticks = s.ticks();
  bool finished = false;
  Clock::time_point finished_at, last_row = Clock::now();
  long next_tick = 0;
  while (true) try {
    msg::TelemetryRow row;
    while (dds::take_one(rec.telemetry, row)) {
      if (row.run() != run) continue;
      if (static_cast<long>(row.tick()) != next_tick)
        return fail("telemetry row of tick " + std::to_string(row.tick()) + " where tick " +
                    std::to_string(next_tick) + " was due (is another simulator on domain " + domain + "?)");
      ++next_tick;
      last_row = Clock::now();
      rd.add_row(from_msg(row));
      progress.show(row.t());
    }
    rd.flush_rows();  // this wake-up's rows, at most 10 ms of them (the recorder's batches)
    msg::RunEvent ev;
    while (dds::take_one(rec.events, ev)) {
      if (ev.run() != run) continue;
      rd.add_event(ev.t(), ev.kind(), ev.detail(), ev.wall_ns());
      try {
        inject(ev.kind(), ev.detail());
      } catch (const std::exception& e) {
        return fail("cannot start " + ev.detail() + " again: " + e.what());
      }
    }
    msg::ProcessStatus st;
    while (dds::take_one(rec.status, st)) {
      if (!ours(st) || (st.run() != run && st.run() != 0)) continue;
      last_status[st.name()] = std::string(state_name(st.state())) + (st.run() == run ? " (this run)" : " (no run)");
      if (st.state() == msg::STATUS_FAILED) return fail(st.name() + " failed: " + st.detail());
      if (st.name() == "simulator" && st.state() == msg::STATUS_FINISHED && st.run() == run) {
        finished = true;
        finished_at = Clock::now();
        const YAML::Node d = YAML::Load(st.detail());
        out.timing.wall_s = d["wall_s"].as<double>();
        out.late_commands = d["late_commands"].as<long>();
        out.overruns = d["overruns"].as<long>();
        out.resends = d["sensor_resends"].as<long>();
        out.reflex_missed = d["reflex_missed"].as<long>();
        out.readers_renewed = d["readers_renewed"].as<long>();
        out.timing.commands = {d["commands_refused"].as<long>(), d["commands_clamped"].as<long>(),
                               d["commands_stale"].as<long>(), d["commands_foreign"].as<long>()};
        if (d["tick_jitter_us_p50"]) {
          out.jitter_p50_us = d["tick_jitter_us_p50"].as<double>();
          out.jitter_p99_us = d["tick_jitter_us_p99"].as<double>();
          out.jitter_max_us = d["tick_jitter_us_max"].as<double>();
        }
      }
    }
    if (!finished && seconds_since(last_row) > kStallTimeout_s)
      return fail("no telemetry for " + std::to_string(static_cast<int>(kStallTimeout_s)) + " s after tick " +
                  std::to_string(next_tick - 1) + ": the run is stalled; the processes' last statuses: " +
                  last_statuses(last_status) + " (logs in " + logs.string() + ")");
    if (finished && rd.rows() >= ticks) break;
    if (finished && seconds_since(finished_at) > 5.0)
      return fail("the simulator finished but only " + std::to_string(rd.rows()) + " of " + std::to_string(ticks) +
                  " telemetry rows arrived");
    if (Child* c = reap(children)) return fail(failed_child(*c));
    if (stop_requested()) return fail("interrupted");
    dds::wait_for_data(rec.ws, 10ms);
  } catch (const std::runtime_error& e) {  // the run directory cannot be written (the disk full): the run ends
    return fail(e.what());
  }
  out.timing.ticks = rd.rows();
  if (out.timing.wall_s <= 0) out.timing.wall_s = seconds_since(t_run);
  for (const auto& c : children)
    if (!c.exited) out.process_scheduling.emplace_back(c.name, scheduling_policy(c.pid));

  // The end: every process leaves on STOP (any child that does not is terminated). Once they have said STOPPED
  // the recorder's participant goes first, and they leave after it (dds::linger_until_unmatched).
  rec.send(run, msg::CONTROL_STOP, "");
  const std::string not_stopped = wait_stopped(rec, run);
  recorder.reset();
  if (o.attach) {
    // The processes are not ours to stop.
    if (!not_stopped.empty())
      std::fprintf(stderr, "orchestrator: no STOPPED status within 3 s from %s (their containers may still run)\n",
                   not_stopped.c_str());
    out.completed = true;
    return out;
  }
  const auto t_stop = Clock::now();
  while (seconds_since(t_stop) < 3.0) {
    reap(children);
    bool all = true;
    for (const auto& c : children) all = all && c.exited;
    if (all) break;
    std::this_thread::sleep_for(10ms);
  }
  std::string unclean;
  for (const auto& c : children)
    if (!c.exited) unclean += (unclean.empty() ? "" : ", ") + c.name;
  stop_all(children, 2.0);
  for (const auto& c : children)
    if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0) && unclean.find(c.name) == std::string::npos) {
      out.failure = failed_child(c);
      return out;
    }
  if (!unclean.empty()) {
    out.failure = "these processes did not leave on STOP within 3 s and were terminated: " + unclean;
    return out;
  }
  out.completed = true;
  return out;
}

}  // namespace neuroloco
