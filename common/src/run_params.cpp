#include "common/run_params.hpp"

namespace neuroloco {

const ParamTable<RunParams>& run_param_table() {
  using R = RunParams;
  static const ParamTable<R> table{
      "",
      {
          Param<R>::text("name", &R::name, "unnamed", "the scenario's name"),
          {"duration", &R::duration, 20.0, 0.05, 36000.0, "s", "simulated time of the run"},
          {"control_rate", &R::control_rate, 60.0, 10.0, 2000.0, "Hz", "control ticks per second (the lab's 60 Hz)"},
          {"hold_until", &R::hold_until, 4.0, 0.0, 36000.0, "s", "the trunk is held in the air until then (0: none)"},
          Param<R>::text("robot", &R::robot, "robots/laikago_like.urdf", "the robot's URDF"),
          {"seed", &R::seed, 1, 0, 2147483647, "1", "seed of every random choice of the run"},
          Param<R>::choice("timing", &R::timing, {"lockstep", "realtime"},
                           "lockstep: the simulator waits for every live leg; realtime: paced by the wall clock"),
          Param<R>::choice("lost_leg_policy", &R::lost_leg_policy, {"hold", "limp"},
                           "a lost leg's servos hold the last set points, or go limp"),
          Param<R>::choice("cpg_start", &R::cpg_start, {"in_phase", "random", "trot", "pace", "bound", "ds_walk", "ls_walk"},
                           "every CPG starts in the same state, each at a phase drawn from the seed, or where the "
                           "named gait puts it (ds_walk: each hind leg a quarter cycle after its fore leg)"),
          {"cpg_start_hind_shift", &R::cpg_start_hind_shift, 0.0, -0.5, 0.5, "cycle",
           "a named cpg_start's hind legs started this much later in their cycle than the gait puts them, both by "
           "the same (ds_walk with 0.1: each hind leg 0.35 of a cycle after its fore leg; 0: the gait as named)"},
          Param<R>::text("impair", &R::impair, "",
                         "impaired links between the legs and the simulator (DDS runs): outgoing UDP datagrams of the "
                         "four legs and the simulator delayed and dropped, e.g. delay_ms=5,jitter_ms=1,loss=0.01,seed=1 "
                         "('' : none; docs/distributed.md, Impaired links)"),
      },
      [](const R& r) {
        if (r.hold_until >= r.duration)
          throw ParamError("hold_until = " + format_number(r.hold_until) + " must be less than duration = " +
                           format_number(r.duration));
      }};
  return table;
}

YAML::Node run_keys(const YAML::Node& root) {
  YAML::Node out(YAML::NodeType::Map);
  if (root && root.IsMap())
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (run_param_table().has(key)) out[key] = kv.second;
    }
  return out;
}

}  // namespace neuroloco
