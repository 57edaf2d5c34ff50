#include "simulator/tick_loop.hpp"

#include <algorithm>
#include <thread>

namespace neuroloco {

TelemetryRecord make_record(long tick, const sim::PlantSensors& s, const std::array<bool, kLegCount>& alive,
                            const std::array<LegReport, kLegCount>& reports, double loop_us) {
  TelemetryRecord r;
  r.tick = tick;
  r.t = s.t;
  r.running = !s.held;
  r.x = s.body.x;
  r.y = s.body.y;
  r.z = s.body.z;
  r.roll = s.body.roll;
  r.pitch = s.body.pitch;
  r.yaw = s.body.yaw;
  r.vx = s.body.vx;
  for (std::size_t i = 0; i < kLegCount; ++i) {
    LegRecord& l = r.legs[i];
    const sim::LegSensors& ls = s.legs[i];
    l.alive = alive[i];
    l.contact = ls.contact;
    l.grf = ls.grf;
    l.foot_height = ls.foot_height;
    l.energy = ls.energy;
    l.report = reports[i];
    for (std::size_t j = 0; j < 3; ++j) {
      l.q[j] = ls.q[j];
      l.foot[j] = ls.foot[j];
      l.limited[j] = ls.limited[j];
    }
  }
  r.loop_us = loop_us;
  return r;
}

namespace {

using Clock = std::chrono::steady_clock;

class Loop {
 public:
  Loop(const Scenario& s, sim::Plant& plant, TickTransport& transport, const TickPolicy& policy, const TickSinks& sinks)
      : s_(s), plant_(plant), tr_(transport), policy_(policy), sinks_(sinks), limp_(s.run.lost_leg_policy == "limp"),
        restarted_(s.faults.size(), false) {
    for (std::size_t i = 0; i < kLegCount; ++i) alive_[i] = tr_.leg_alive(i);
    reflex_alive_ = tr_.reflex_alive();
  }

  TickStats run() {
    TickStats st;
    const bool lockstep = policy_.lockstep;
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s_.control_period()));
    std::array<sim::LegSetPoint, kLegCount> set{};
    std::array<LegReport, kLegCount> reports{};
    sim::PlantSensors sensors = plant_.sensors();
    for (std::size_t i = 0; i < kLegCount; ++i)
      for (std::size_t j = 0; j < 3; ++j) set[i].q[j] = sensors.legs[i].q[j];  // hold the initial pose
    bool any_alive = true;  // some leg was alive at the previous tick
    bool dropped = false;
    const long ticks = s_.ticks();
    const auto t_start = Clock::now();
    auto next_tick = t_start;

    for (long n = 0; n < ticks && !stopped(); ++n) {
      const auto tick = static_cast<std::uint32_t>(n);
      t_ = sensors.t;
      if (!sensors.held && !dropped) {
        dropped = true;
        event("drop", "the trunk is released");
      }
      faults(n);
      // Lockstep with every leg lost at once (the whole machine stalled past the lease): without a leg to wait
      // for, the ticks would race ahead of the legs, which could then never answer a current tick and rejoin.
      // Hold the tick until one is back (at most all_lost_wait, then go on and say so).
      if (lockstep && any_alive) {
        update_liveliness();
        const auto deadline = Clock::now() + policy_.all_lost_wait;
        while (!some_leg_alive() && Clock::now() < deadline && !stopped()) {
          tr_.pause();
          update_liveliness();
        }
        if (!some_leg_alive())
          event("all_legs_lost", "no leg came back within " + format_number(static_cast<double>(policy_.all_lost_wait.count()) / 1000.0) +
                                     " s; the ticks go on without the legs");
      }
      any_alive = some_leg_alive();
      const auto t_pub = Clock::now();  // the round trip includes the fan-out
      tr_.send(tick, sensors);

      // Collect the commands of tick n. In lockstep a live leg that has not answered within resend_after is sent
      // its sensors again (a leg that has just joined, or a sample lost); it answers a repeat without stepping.
      std::array<bool, kLegCount> got{};
      std::array<Clock::time_point, kLegCount> sent;
      sent.fill(t_pub);
      auto t_all = t_pub;
      const auto deadline = lockstep ? Clock::time_point::max() : next_tick + period;
      while (true) {
        tr_.take(tick, got, set, reports);
        update_liveliness();
        if (lockstep)
          for (std::size_t i = 0; i < kLegCount; ++i)
            if (alive_[i] && !got[i] && Clock::now() - sent[i] > policy_.resend_after) {
              tr_.resend(i);
              sent[i] = Clock::now();
              ++st.resends;
            }
        bool all = true;
        for (std::size_t i = 0; i < kLegCount; ++i) all = all && (got[i] || !alive_[i]);
        if (all || Clock::now() >= deadline || stopped()) {
          t_all = Clock::now();
          break;
        }
        auto wait = std::chrono::milliseconds(20);
        if (!lockstep)
          wait = std::min(wait, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()) +
                                    std::chrono::milliseconds(1));
        std::array<bool, kLegCount> awaited{};
        for (std::size_t i = 0; i < kLegCount; ++i) awaited[i] = alive_[i] && !got[i];
        tr_.wait_for_commands(tick, awaited, wait);
      }
      for (std::size_t i = 0; i < kLegCount; ++i)
        if (alive_[i] && !got[i]) ++st.late;  // realtime: the newest command it has is used instead

      const double loop_us =
          policy_.measure_loop ? std::chrono::duration<double, std::micro>(t_all - t_pub).count() : 0.0;
      TelemetryRecord rec = make_record(n, sensors, alive_, reports, loop_us);
      for (std::size_t i = 0; i < kLegCount; ++i) rec.legs[i].latency = tr_.latency(i);
      if (sinks_.row) sinks_.row(rec);
      if (sinks_.progress && n % 60 == 0) sinks_.progress(sensors.t);
      sensors = plant_.step(set);
      st.ticks = n + 1;
      if (!lockstep) {
        next_tick += period;
        if (Clock::now() > next_tick) ++st.overruns;  // this tick ran into the next one's period
        std::this_thread::sleep_until(next_tick);
        // Jitter: how far the next tick starts from its due time (the wake-up's lateness, or an overrun's).
        st.jitter_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - next_tick).count());
      }
    }
    st.commands.refused = plant_.rejected_set_points();
    st.commands.clamped = plant_.clamped_set_points();
    st.interrupted = stopped();
    st.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
    return st;
  }

 private:
  bool stopped() const { return sinks_.stop && sinks_.stop(); }
  void event(const std::string& kind, const std::string& detail) const {
    if (sinks_.event) sinks_.event(t_, kind, detail);
  }
  bool some_leg_alive() const { return std::any_of(alive_.begin(), alive_.end(), [](bool a) { return a; }); }

  void update_liveliness() {
    for (std::size_t i = 0; i < kLegCount; ++i) {
      const bool now = tr_.leg_alive(i);
      if (now == alive_[i]) continue;
      alive_[i] = now;
      event(now ? "leg_rejoined" : "leg_lost", leg_name(static_cast<int>(i)));
      if (limp_) plant_.set_leg_enabled(static_cast<int>(i), now);
    }
    const bool reflex = tr_.reflex_alive();
    if (reflex != reflex_alive_) {
      reflex_alive_ = reflex;
      event(reflex ? "reflex_rejoined" : "reflex_lost", "body_reflex");
    }
  }

  bool is_alive(const Fault& f) {
    update_liveliness();
    if (f.kill == "body_reflex") return reflex_alive_;
    return alive_[static_cast<std::size_t>(*leg_index(f.kill))];
  }

  // In lockstep the tick is held until `done`, so that a kill and a rejoin fall on the same ticks in every run;
  // in realtime the run goes on.
  void hold(const Fault& f, const std::function<bool()>& done, const std::string& what) {
    if (!policy_.lockstep) return;
    const auto deadline = Clock::now() + policy_.fault_wait;
    while (!done() && !stopped()) {
      if (Clock::now() > deadline) {
        event("fault_timeout", f.process() + " was not " + what + " within " +
                                   std::to_string(policy_.fault_wait.count() / 1000) + " s of wall time; the run goes on");
        return;
      }
      tr_.pause();
    }
  }

  // The scenario's faults due at tick n's time: restarts first (a process may be restarted and killed again at
  // the same tick). A process killed at tick n has answered tick n - 1; the body reflex's answer to n - 1 is
  // awaited before it is killed, so the legs still get it at n.
  void faults(long n) {
    for (std::size_t k = 0; k < kills_done_; ++k) {
      const Fault& f = s_.faults[k];
      if (!f.restarts() || f.restart_at() > t_ + 1e-9 || restarted_[k]) continue;
      restarted_[k] = true;
      event("restart_due", f.process());
      tr_.restart(f);
      hold(f, [&] { return is_alive(f); }, "back");
    }
    for (; kills_done_ < s_.faults.size() && s_.faults[kills_done_].at <= t_ + 1e-9; ++kills_done_) {
      const Fault& f = s_.faults[kills_done_];
      if (f.kill == "body_reflex")
        hold(f,
             [&] {
               const bool answered = tr_.reflex_answered(n - 1);
               update_liveliness();
               return answered || !reflex_alive_;
             },
             "done with tick " + std::to_string(n - 1));
      event("fault_due", f.process());
      tr_.kill(f);
      hold(f, [&] { return !is_alive(f); }, "seen lost");
    }
  }

  const Scenario& s_;
  sim::Plant& plant_;
  TickTransport& tr_;
  const TickPolicy policy_;
  const TickSinks& sinks_;
  const bool limp_;
  double t_ = 0;  // the simulated time of the tick being run
  std::array<bool, kLegCount> alive_{};
  bool reflex_alive_ = false;
  std::size_t kills_done_ = 0;  // faults (in time order) whose kill is done
  std::vector<bool> restarted_;  // the restart of faults[k] is done
};

}  // namespace

TickStats run_ticks(const Scenario& s, sim::Plant& plant, TickTransport& transport, const TickPolicy& policy,
                    const TickSinks& sinks) {
  return Loop(s, plant, transport, policy, sinks).run();
}

}  // namespace neuroloco
