#include "orchestrator/bench.hpp"

#include <algorithm>
#include <arpa/inet.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <netinet/in.h>
#include <sstream>
#include <stdexcept>
#include <sys/socket.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "analysis/json.hpp"
#include "common/dds.hpp"
#include "common/process.hpp"
#include "common/stats.hpp"
#include "orchestrator/children.hpp"

namespace neuroloco {

using namespace std::chrono_literals;

namespace {

struct Stats {
  double p50 = NAN, p90 = NAN, p99 = NAN, max = NAN;
  std::size_t n = 0;
};

Stats stats_of(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  s.p50 = percentile(v, 50);
  s.p90 = percentile(v, 90);
  s.p99 = percentile(v, 99);
  s.max = percentile(v, 100);
  return s;
}

double us_since(std::int64_t t0) { return static_cast<double>(monotonic_ns() - t0) / 1e3; }

// Raw UDP round trips on loopback: a forked echo process and this one, small datagrams, blocking sockets.
std::vector<double> udp_round_trips(int samples) {
  const int server = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  if (server < 0 || ::bind(server, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
    throw std::runtime_error("bench: cannot bind a UDP socket on 127.0.0.1");
  socklen_t len = sizeof addr;
  ::getsockname(server, reinterpret_cast<sockaddr*>(&addr), &len);
  const pid_t echo = ::fork();
  if (echo == 0) {
    char buf[256];
    for (int i = 0; i < samples + 10; ++i) {
      sockaddr_in from{};
      socklen_t fl = sizeof from;
      const ssize_t n = ::recvfrom(server, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &fl);
      if (n <= 0) break;
      ::sendto(server, buf, static_cast<std::size_t>(n), 0, reinterpret_cast<sockaddr*>(&from), fl);
    }
    ::_exit(0);
  }
  const int client = ::socket(AF_INET, SOCK_DGRAM, 0);
  timeval tv{1, 0};
  ::setsockopt(client, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char msg[96] = {0};  // about the size of a LegSensor sample
  std::vector<double> rtt;
  for (int i = 0; i < samples + 10; ++i) {
    const std::int64_t t0 = monotonic_ns();
    ::sendto(client, msg, sizeof msg, 0, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    char buf[256];
    if (::recv(client, buf, sizeof buf, 0) <= 0) break;
    if (i >= 10) rtt.push_back(us_since(t0));  // the first few warm up
  }
  ::close(client);
  ::kill(echo, SIGKILL);
  ::waitpid(echo, nullptr, 0);
  ::close(server);
  return rtt;
}

const char* transport_name(dds::Transport t) { return t == dds::Transport::kShm ? "shm" : "udp"; }

// Fast DDS round trips with the QoS of the per-tick topics (reliable, keep last 8) between this process and
// `echoes` echo processes (`orchestrator bench-echo`), over one transport: a round trip ends when every echo has
// answered (with 4 echoes, the shape of our tick: one fan-out to four legs and back).
std::vector<double> dds_round_trips(const std::string& self, int domain, dds::Transport transport, int samples,
                                    int echoes = 1) {
  std::vector<Child> children;
  for (int k = 0; k < echoes; ++k)
    children.push_back(spawn("bench_echo", {self, "bench-echo", "--domain", std::to_string(domain), "--transport",
                                            transport_name(transport)},
                             "/dev/null"));
  std::vector<double> rtt;
  {
    dds::Node node("bench_ping", domain, transport, "");  // the floor: not secured
    auto* w = node.writer(node.topic<msg::LegSensorPubSubType>("bench/ping"), dds::Role::kTick);
    auto* r = node.reader(node.topic<msg::LegSensorPubSubType>("bench/pong"), dds::Role::kTick);
    dds::fdds::WaitSet ws;
    dds::attach_data_available(ws, r);
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    auto all_matched = [&] {
      return dds::matched_readers(w) == echoes &&
             dds::matched_writers(r) == echoes;
    };
    while (!all_matched() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
    if (!all_matched()) {
      stop_all(children, 1.0);
      throw std::runtime_error(std::string("bench: the DDS echo process was not discovered over ") + transport_name(transport));
    }
    std::this_thread::sleep_for(200ms);
    msg::LegSensor m;
    for (int i = 0; i < samples + 20 && !stop_requested(); ++i) {
      m.tick(static_cast<std::uint32_t>(i));
      const std::int64_t t0 = monotonic_ns();
      w->write(&m);
      int got = 0;
      while (got < echoes && us_since(t0) < 1e6) {
        dds::wait_for_data(ws, 100ms);
        msg::LegSensor back;
        while (dds::take_one(r, back)) got += back.tick() == static_cast<std::uint32_t>(i);
      }
      if (got == echoes && i >= 20) rtt.push_back(us_since(t0));
    }
    m.tick(0xFFFFFFFFu);  // tells the echo to leave
    w->write(&m);
    std::this_thread::sleep_for(100ms);
  }
  stop_all(children, 2.0);
  return rtt;
}

std::string row(const char* name, const Stats& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "  %-34s %8.1f %8.1f %8.1f %9.1f   (%zu samples)\n", name, s.p50, s.p90, s.p99, s.max, s.n);
  return buf;
}

// wall_s / ticks of a run directory's summary.json, in microseconds: the mean wall time of one of its ticks.
double wall_us_per_tick(const std::string& dir) {
  std::ifstream f(dir + "/summary.json");
  std::stringstream ss;
  ss << f.rdbuf();
  const analysis::Json t = analysis::Json::parse(ss.str()).at("timing");
  return 1e6 * t.at("wall_s").as_number() / t.at("ticks").as_number();
}

}  // namespace

int bench_echo(int domain, const std::string& transport) {
  dds::Node node("bench_echo", domain, transport == "shm" ? dds::Transport::kShm : dds::Transport::kUdp, "");
  auto* w = node.writer(node.topic<msg::LegSensorPubSubType>("bench/pong"), dds::Role::kTick);
  auto* r = node.reader(node.topic<msg::LegSensorPubSubType>("bench/ping"), dds::Role::kTick);
  dds::fdds::WaitSet ws;
  dds::attach_data_available(ws, r);
  while (!stop_requested()) {
    dds::wait_for_data(ws, 100ms);
    msg::LegSensor m;
    while (dds::take_one(r, m)) {
      if (m.tick() == 0xFFFFFFFFu) return 0;
      w->write(&m);
    }
  }
  return 0;
}

int bench_latency(const BenchOptions& o) {
  std::printf("latency on this machine (round trips, microseconds; %d samples each)\n", o.samples);
  std::printf("  %-34s %8s %8s %8s %9s\n", "", "p50", "p90", "p99", "max");
  const Stats udp = stats_of(udp_round_trips(o.samples));
  std::printf("%s", row("raw UDP, loopback", udp).c_str());
  std::fflush(stdout);
  const Stats shm = stats_of(dds_round_trips(o.self, o.domain, dds::Transport::kShm, o.samples));
  std::printf("%s", row("Fast DDS ping-pong, shared memory", shm).c_str());
  std::fflush(stdout);
  const Stats dudp = stats_of(dds_round_trips(o.self, o.domain, dds::Transport::kUdp, o.samples));
  std::printf("%s", row("Fast DDS ping-pong, UDPv4", dudp).c_str());
  std::fflush(stdout);
  const Stats fan = stats_of(dds_round_trips(o.self, o.domain, dds::Transport::kShm, o.samples, 4));
  std::printf("%s", row("Fast DDS fan-out to 4 echoes, shm", fan).c_str());
  std::fflush(stdout);
  const Stats fan_udp = stats_of(dds_round_trips(o.self, o.domain, dds::Transport::kUdp, o.samples, 4));
  std::printf("%s", row("Fast DDS fan-out to 4 echoes, UDPv4", fan_udp).c_str());
  std::fflush(stdout);
  Stats loop;
  if (!o.loop_run_dir.empty()) {
    // loop_us of a lockstep run made by the caller: column 'loop_us' of its telemetry, the running ticks.
    std::ifstream f(o.loop_run_dir + "/telemetry.csv");
    std::string header, line;
    std::getline(f, header);
    std::vector<double> v;
    while (std::getline(f, line)) {
      const auto comma = line.rfind(',');
      if (comma != std::string::npos) v.push_back(std::strtod(line.c_str() + comma + 1, nullptr));
    }
    loop = stats_of(v);
    std::printf("%s", row("our lockstep tick (loop_us)", loop).c_str());
  }
  std::printf("ratios of the medians: ping-pong shm / raw UDP %.2f, ping-pong udp / raw UDP %.2f", shm.p50 / udp.p50,
              dudp.p50 / udp.p50);
  std::printf(", fan-out to 4 / ping-pong shm %.2f", fan.p50 / shm.p50);
  if (loop.n) std::printf(", loop / ping-pong shm %.2f, loop / fan-out to 4 %.2f", loop.p50 / shm.p50, loop.p50 / fan.p50);
  std::printf("\n");
  if (!o.loop_run_dir.empty() && !o.inprocess_run_dir.empty()) {
    // The runs use UDPv4 (dds::Node's default), so the UDPv4 fan-out is their floor's DDS part.
    const double plant = wall_us_per_tick(o.inprocess_run_dir), full = wall_us_per_tick(o.loop_run_dir);
    const double floor = fan_udp.p50 + plant;
    std::printf("a whole lockstep tick, wall_s / ticks of the same scenario's runs (microseconds):\n");
    std::printf("  %-52s %9.1f\n", "in-process tick: the plant and the circuits", plant);
    std::printf("  %-52s %9.1f\n", "floor: fan-out to 4 over UDPv4 (p50) + plant tick", floor);
    std::printf("  %-52s %9.1f\n", "full lockstep tick over DDS", full);
    std::printf("full tick / floor %.2f, full tick / plant tick %.2f\n", full / floor, full / plant);
  }
  return 0;
}

}  // namespace neuroloco
