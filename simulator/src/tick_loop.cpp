#include "simulator/tick_loop.hpp"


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
    l.fz = ls.foot_clearance;
    l.energy = ls.energy;
    l.report = reports[i];
    for (std::size_t j = 0; j < 3; ++j) l.q[j] = ls.q[j];
  }
  r.loop_us = loop_us;
  return r;
}

}  // namespace neuroloco
