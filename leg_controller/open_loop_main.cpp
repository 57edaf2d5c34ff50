// leg_open_loop: runs one leg's neural circuit without a robot and writes its signals, so the circuit can be
// looked at before the plant and the DDS loop exist. For a time the leg is "held" (no feedback); then the
// foot is loaded by a synthetic rhythm (a load during part of each period, as the body would impose it),
// which shows the ground-force feedback entraining the CPG and the learner adapting the gain. That load is
// not physics: the robot comes with the plant.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "leg_controller/leg_circuit.hpp"

int main(int argc, char** argv) {
  using namespace neuroloco;
  CLI::App app{"Run one leg's neural circuit (paper Fig. 2) open-loop and write its signals to CSV."};
  std::string config, out_dir = "runs/open_loop";
  double duration = 20.0, rate = 60.0, hold_until = 4.0, load = 1.0, load_period = 1.0, load_duty = 0.6;
  app.add_option("--config", config, "YAML file with 'controller:' and 'joint_map:' sections")->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output directory (created)");
  app.add_option("--duration", duration, "simulated seconds")->check(CLI::Range(0.1, 3600.0));
  app.add_option("--rate", rate, "control rate, Hz")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--hold-until", hold_until, "seconds held in the air before the synthetic ground")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--load", load, "peak synthetic load, in units of controller.grf_norm")->check(CLI::Range(0.0, 10.0));
  app.add_option("--load-period", load_period, "period of the synthetic load, s")->check(CLI::Range(0.05, 100.0));
  app.add_option("--load-duty", load_duty, "share of each period under load")->check(CLI::Range(0.05, 0.95));
  bool list = false;
  app.add_flag("--list-params", list, "print every parameter with its default, range, units and meaning");
  CLI11_PARSE(app, argc, argv);

  if (list) {
    std::cout << controller_param_table().describe() << joint_map_param_table().describe();
    return 0;
  }
  try {
    const ControllerParams p = config.empty() ? controller_param_table().defaults() : controller_param_table().load_file(config);
    const JointMap map = config.empty() ? joint_map_param_table().defaults() : joint_map_param_table().load_file(config);
    LegCircuit leg(p, map);

    std::filesystem::create_directories(out_dir);
    const std::string path = out_dir + "/open_loop.csv";
    std::ofstream csv(path);
    if (!csv) throw std::runtime_error("cannot write " + path);
    csv << "tick,t,phase,grf,F,fe,gamma1,o1,o2,pcpg1,pcpg2,mn1,mn2,mn3,q_cmd1,q_cmd2,q_cmd3\n";
    const long ticks = static_cast<long>(duration * rate + 0.5);
    LegOutput out;
    for (long n = 0; n < ticks; ++n) {
      const double t = static_cast<double>(n) / rate;
      LegInput in;
      in.phase = t < hold_until ? RunPhase::kHeld : RunPhase::kRunning;
      if (in.phase == RunPhase::kRunning) {
        // A half-sine load during the first load_duty of each period after the drop.
        const double phase = std::fmod(t - hold_until, load_period) / load_period;
        in.grf = phase < load_duty ? load * p.grf_norm * std::sin(M_PI * phase / load_duty) : 0.0;
      }
      out = leg.step(in);
      char row[512];
      std::snprintf(row, sizeof row, "%ld,%.6f,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                    n, t, in.phase == RunPhase::kHeld ? "held" : "running", in.grf, out.F, out.fe, out.gamma1, out.o1,
                    out.o2, out.pcpg1, out.pcpg2, out.mn[0], out.mn[1], out.mn[2], out.q_cmd[0], out.q_cmd[1],
                    out.q_cmd[2]);
      csv << row;
    }
    std::cout << "leg_open_loop: " << ticks << " ticks written to " << path << "\n";
  } catch (const std::exception& e) {
    std::cerr << "leg_open_loop: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
