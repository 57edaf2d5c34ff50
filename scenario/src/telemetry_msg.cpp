#include "scenario/telemetry_msg.hpp"

namespace neuroloco {

msg::TelemetryRow to_msg(const TelemetryRecord& r, std::uint64_t run) {
  msg::TelemetryRow m;
  m.run(run);
  m.tick(static_cast<std::uint32_t>(r.tick));
  m.t(r.t);
  m.phase(r.running ? msg::PHASE_RUNNING : msg::PHASE_HELD);
  m.x(r.x);
  m.y(r.y);
  m.z(r.z);
  m.roll(r.roll);
  m.pitch(r.pitch);
  m.yaw(r.yaw);
  m.vx(r.vx);
  for (std::size_t i = 0; i < kLegCount; ++i) {
    const LegRecord& l = r.legs[i];
    msg::LegTelemetry& t = m.legs()[i];
    t.alive(l.alive);
    t.contact(l.contact);
    t.grf(l.grf);
    t.foot_height(l.foot_height);
    t.gamma1(l.report.gamma1);
    t.o1(l.report.o1);
    t.o2(l.report.o2);
    t.fe(l.report.fe);
    for (std::size_t j = 0; j < 3; ++j) {
      t.q()[j] = l.q[j];
      t.q_cmd()[j] = l.report.q_cmd[j];
      t.foot()[j] = l.foot[j];
      t.limited()[j] = l.limited[j];
    }
    t.rfx_hip2(l.report.rfx_hip2);
    t.rfx_knee(l.report.rfx_knee);
    t.energy(l.energy);
    t.to_leg_us(l.latency.to_leg_us);
    t.compute_us(l.latency.compute_us);
    t.to_sim_us(l.latency.to_sim_us);
  }
  m.loop_us(r.loop_us);
  return m;
}

TelemetryRecord from_msg(const msg::TelemetryRow& m) {
  TelemetryRecord r;
  r.tick = m.tick();
  r.t = m.t();
  r.running = m.phase() == msg::PHASE_RUNNING;
  r.x = m.x();
  r.y = m.y();
  r.z = m.z();
  r.roll = m.roll();
  r.pitch = m.pitch();
  r.yaw = m.yaw();
  r.vx = m.vx();
  for (std::size_t i = 0; i < kLegCount; ++i) {
    LegRecord& l = r.legs[i];
    const msg::LegTelemetry& t = m.legs()[i];
    l.alive = t.alive();
    l.contact = t.contact();
    l.grf = t.grf();
    l.foot_height = t.foot_height();
    l.report.gamma1 = t.gamma1();
    l.report.o1 = t.o1();
    l.report.o2 = t.o2();
    l.report.fe = t.fe();
    for (std::size_t j = 0; j < 3; ++j) {
      l.q[j] = t.q()[j];
      l.report.q_cmd[j] = t.q_cmd()[j];
      l.foot[j] = t.foot()[j];
      l.limited[j] = t.limited()[j];
    }
    l.report.rfx_hip2 = t.rfx_hip2();
    l.report.rfx_knee = t.rfx_knee();
    l.energy = t.energy();
    l.latency = {t.to_leg_us(), t.compute_us(), t.to_sim_us()};
  }
  r.loop_us = m.loop_us();
  return r;
}

}  // namespace neuroloco
