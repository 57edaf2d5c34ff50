// plant_bench: the plant's real-time factor (simulated seconds per wall second, this thread only), standing and
// with a scripted trot, the step-halving accuracy figures, the cleanliness of the standing contact forces on
// physics substeps, and creep under a sideways push. Reports; never asserts a speed.
//
//   plant_bench                         # everything, 5 runs each, median reported
//   plant_bench --mode stand --seconds 2 --runs 1    # a fixed short run (scripts/callgrind_plant.sh uses it)
// Options: --mode stand|trot|clean|accuracy|gait|all, --seconds S (simulated, per run), --runs N, --substeps N,
// --urdf PATH, --set key=value (a plant or terrain parameter, repeatable); --params lists every parameter.
//
//   plant_bench --mode gait --gait walk --freq 1.3 --duty 0.72 --stroke 0.16 --lift 0.10
// walks the body with an ideal foot path, no neural circuit: each foot follows a straight stance line and a
// smooth swing in its hip frame, by inverse kinematics, with a trot's or a diagonal-sequence walk's lags;
// it reports speed, heading, drift and falls over the last 10 s (docs/locomotion.md uses it to tell the body's
// limits from the foot path's). --gait trot|walk|pace, --freq Hz, --duty, --stroke m (foot travel in stance),
// --lift m (swing height), --height m (hip to foot-sphere centre in stance), --hip1 rad, --x0 m (stance centre
// ahead of the hip), --seeds N (landing phases spread over the cycle).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "simulator/plant.hpp"
#include "simulator/robot_model.hpp"

using namespace neuroloco;
using namespace neuroloco::sim;

namespace {

struct Options {
  std::string mode = "all";
  double seconds = 10;
  int runs = 5;
  int substeps = 0;  // 0: the default
  std::string urdf = std::string(NEUROLOCO_ROBOTS_DIR) + "/laikago_like.urdf";
  std::vector<std::pair<std::string, std::string>> sets;  // --set key=value (plant or terrain parameters)
  // --mode gait
  std::string gait = "trot";
  double freq = 1.8, duty = 0.6, stroke = 0.15, lift = 0.08, height = 0.39, hip1 = 0.0855, x0 = 0.0;
  int seeds = 1;
};

Options g_options;

PlantParams params_with(int substeps) {
  PlantParams p = plant_param_table().defaults();
  for (const auto& [k, v] : g_options.sets)
    if (k.rfind("obstacle.", 0) != 0) plant_param_table().set(p, k, v, "--set");
  if (substeps > 0) p.substeps = substeps;
  return p;
}

TerrainParams terrain_with() {
  TerrainParams t = terrain_param_table().defaults();
  for (const auto& [k, v] : g_options.sets)
    if (k.rfind("obstacle.", 0) == 0) terrain_param_table().set(t, k, v, "--set");
  return t;
}

std::array<LegSetPoint, kLegs> stand_pose(const PlantParams& p) {
  std::array<LegSetPoint, kLegs> s{};
  for (auto& l : s) l = {{p.initial_hip1, p.initial_hip2, p.initial_knee}};
  return s;
}

// A scripted trot: diagonal pairs (RF+LH, RH+LF) half a cycle apart at 2 Hz; hip2 swings +-0.08 rad
// sinusoidally, the knee flexes up to 0.3 rad during the forward swing (while hip2 moves forward). Open loop:
// it walks about 0.27 m/s and slowly turns (the diagonal pairs are not mirror images), so the distance is the
// path length in the horizontal plane.
std::array<LegSetPoint, kLegs> trot_pose(const PlantParams& p, double t) {
  constexpr double kPi = 3.14159265358979323846;
  const double w = 2 * kPi * 2.0;  // 2 Hz
  const double phase[kLegs] = {0, kPi, kPi, 0};  // RF, RH, LF, LH
  std::array<LegSetPoint, kLegs> s{};
  for (int l = 0; l < kLegs; ++l) {
    const double a = w * t + phase[l];
    s[static_cast<std::size_t>(l)] = {{p.initial_hip1, p.initial_hip2 + 0.08 * std::sin(a),
                                       p.initial_knee + 0.3 * std::max(0.0, std::cos(a))}};
  }
  return s;
}

struct RunResult {
  double rtf = 0;
  double z_mean = 0;        // trunk height, mean over the last second (m)
  double front_share = 0;   // front legs' share of the total vertical GRF, last second
  double grf_sum = 0;       // total vertical GRF, mean over the last second (N)
  double distance = 0;      // path length walked in the horizontal plane (m)
  double dx = 0;            // net x travelled (m)
  bool finite = true;
};

RunResult run(const Options& o, bool trot, int substeps) {
  const PlantParams p = params_with(substeps);
  Plant plant(o.urdf, p, terrain_param_table().defaults(), 60.0, 0.0);
  const long ticks = std::lround(o.seconds * 60.0);
  const long last_second = std::max(1L, ticks - 60);
  RunResult r;
  double z_sum = 0, front = 0, total = 0;
  long n = 0;
  double px = plant.sensors().body.x, py = plant.sensors().body.y;
  const double x0 = px;
  const auto t_start = std::chrono::steady_clock::now();
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) / 60.0;
    const PlantSensors s = plant.step(trot ? trot_pose(p, t) : stand_pose(p));
    r.distance += std::hypot(s.body.x - px, s.body.y - py);
    px = s.body.x;
    py = s.body.y;
    if (k >= last_second) {
      z_sum += s.body.z;
      for (int l = 0; l < kLegs; ++l) {
        total += s.legs[static_cast<std::size_t>(l)].grf;
        if (l == 0 || l == 2) front += s.legs[static_cast<std::size_t>(l)].grf;
      }
      ++n;
    }
    if (!std::isfinite(s.body.z)) {
      r.finite = false;
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const PlantSensors end = plant.sensors();
  r.rtf = plant.time() / wall;
  r.z_mean = z_sum / static_cast<double>(std::max(1L, n));
  r.front_share = total > 0 ? front / total : 0;
  r.grf_sum = total / static_cast<double>(std::max(1L, n));
  r.dx = end.body.x - x0;
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void report_rtf(const Options& o, bool trot) {
  std::vector<double> rtf;
  RunResult last;
  for (int i = 0; i < o.runs; ++i) {
    last = run(o, trot, o.substeps);
    rtf.push_back(last.rtf);
  }
  std::printf("%-6s RTF median %.1fx over %d runs of %.1f s (min %.1fx, max %.1fx)", trot ? "trot" : "stand",
              median(rtf), o.runs, o.seconds, *std::min_element(rtf.begin(), rtf.end()),
              *std::max_element(rtf.begin(), rtf.end()));
  std::printf("  | last run: z %.4f m, sum GRF %.1f N (last second), front share %.3f", last.z_mean, last.grf_sum,
              last.front_share);
  if (trot) std::printf(", walked %.3f m (net x %.3f m)", last.distance, last.dx);
  std::printf("%s\n", last.finite ? "" : "  NON-FINITE");
}

// Standing, sensors read on every physics step (control rate = physics rate, same step). Per-foot GRF mean, std
// and the rms change from one physics step to the next (chatter shows there) over t = 2..5 s (the sway left
// from the start on the ground still decaying) and 6..9 s (settled); then a constant 20 N sideways push from
// t = 9 s and the trunk's drift between its mean positions over 11..14 s and 14..17 s.
struct GrfStats {
  std::array<double, kLegs> sum{}, sum2{}, diff2{}, prev{};
  double total = 0;
  long count = 0;
  void add(const PlantSensors& s) {
    double tot = 0;
    for (std::size_t l = 0; l < kLegs; ++l) {
      const double g = s.legs[l].grf;
      sum[l] += g;
      sum2[l] += g * g;
      if (count > 0) diff2[l] += (g - prev[l]) * (g - prev[l]);
      prev[l] = g;
      tot += g;
    }
    total += tot;
    ++count;
  }
  void print(const char* window, double mg) const {
    const double n = static_cast<double>(count);
    std::printf("       t = %s s: total GRF %.2f N vs m g %.2f N (%+.3f%%)\n", window, total / n, mg,
                100 * (total / n / mg - 1));
    for (std::size_t l = 0; l < kLegs; ++l) {
      const double mean = sum[l] / n;
      std::printf("         %s GRF mean %.2f N, std %.3f N, rms change from one physics step to the next %.4f N\n",
                  kLegNames[l], mean, std::sqrt(std::max(0.0, sum2[l] / n - mean * mean)), std::sqrt(diff2[l] / (n - 1)));
    }
  }
};

void report_clean(const Options& o) {
  const PlantParams base = params_with(o.substeps);
  PlantParams p = base;
  const int n = p.substeps;
  p.substeps = 1;
  const double rate = 60.0 * n;
  Plant plant(o.urdf, p, terrain_param_table().defaults(), rate, 0.0);
  const auto pose = stand_pose(base);
  GrfStats early, settled;
  double ya = 0, yb = 0, xa = 0, xb = 0;
  long na = 0, nb = 0;
  while (plant.time() < 17.0 - 1e-9) {
    const PlantSensors s = plant.step(pose);
    if (s.t > 2.0 && s.t <= 5.0) early.add(s);
    if (s.t > 6.0 && s.t <= 9.0) settled.add(s);
    if (std::abs(s.t - 9.0) < 0.5 / rate) plant.set_trunk_force(0, 20, 0);
    if (s.t > 11.0 && s.t <= 14.0) { ya += s.body.y; xa += s.body.x; ++na; }
    if (s.t > 14.0 && s.t <= 17.0) { yb += s.body.y; xb += s.body.x; ++nb; }
  }
  const double mg = plant.total_mass() * base.gravity;
  std::printf("clean  standing, sensors at every physics step (h = %.3f ms):\n", 1e3 * plant.physics_step());
  early.print("2..5", mg);
  settled.print("6..9", mg);
  std::printf("creep  20 N sideways push from t = 9 s: drift between the means over 11..14 s and 14..17 s: "
              "y %.5f m/s, x %.5f m/s (lean: y %.4f m)\n",
              (yb / static_cast<double>(nb) - ya / static_cast<double>(na)) / 3.0,
              (xb / static_cast<double>(nb) - xa / static_cast<double>(na)) / 3.0, yb / static_cast<double>(nb));
}

void report_accuracy(const Options& o) {
  const int n = o.substeps > 0 ? o.substeps : plant_param_table().defaults().substeps;
  Options ten = o;
  ten.seconds = 10;
  const RunResult s1 = run(ten, false, n), s2 = run(ten, false, 2 * n);
  const RunResult t1 = run(ten, true, n), t2 = run(ten, true, 2 * n);
  auto pct = [](double a, double b) { return 100.0 * (b - a) / a; };
  std::printf("accuracy  step %.3f ms vs halved %.3f ms:\n", 1e3 / (60.0 * n), 1e3 / (120.0 * n));
  std::printf("  standing height %.5f vs %.5f m (%+.3f%%)\n", s1.z_mean, s2.z_mean, pct(s1.z_mean, s2.z_mean));
  std::printf("  standing front GRF share %.4f vs %.4f (%+.3f%%)\n", s1.front_share, s2.front_share,
              pct(s1.front_share, s2.front_share));
  std::printf("  trot distance walked in %.0f s %.4f vs %.4f m (%+.2f%%); net x %.4f vs %.4f m (%+.2f%%)\n",
              ten.seconds, t1.distance, t2.distance, pct(t1.distance, t2.distance), t1.dx, t2.dx, pct(t1.dx, t2.dx));
}

// The scripted Cartesian gait (--mode gait): per leg, phase u = frac(f t + lag); stance (u < duty) moves the foot
// from x0 + stroke/2 to x0 - stroke/2 at the stance height, swing brings it back with a raised-cosine x and a
// sine-squared lift (zero vertical speed at lift-off and touchdown). Inverse kinematics of the leg's sagittal
// plane (thigh L1, calf L2 from the URDF), knee flexed.
void report_gait(const Options& o) {
  constexpr double kPi = 3.14159265358979323846;
  static const std::array<std::pair<const char*, std::array<double, kLegs>>, 3> kLags{
      {{"trot", {0, 0.5, 0.5, 0}}, {"walk", {0, 0.25, 0.5, 0.75}}, {"pace", {0, 0, 0.5, 0.5}}}};
  const std::array<double, kLegs>* lag = nullptr;
  for (const auto& [name, l] : kLags)
    if (o.gait == name) lag = &l;
  if (!lag) throw std::invalid_argument("--gait " + o.gait + ": expected trot, walk or pace");
  if (!(o.duty > 0 && o.duty < 1) || !(o.freq > 0))
    throw std::invalid_argument("--duty must lie in (0, 1) and --freq be > 0");
  const RobotDesc robot = load_urdf(o.urdf);
  const double L1 = robot.joint("RF_knee").origin.p.norm();
  const double L2 = robot.joint(robot.has_joint("RF_ankle") ? "RF_ankle" : "RF_foot_spring").origin.p.norm();
  auto ik = [&](double x, double z, double& q2, double& q3) {
    const double c = std::clamp((x * x + z * z - L1 * L1 - L2 * L2) / (2 * L1 * L2), -1.0, 1.0);
    q3 = std::acos(c);
    q2 = std::atan2(x, -z) - std::atan2(L2 * std::sin(q3), L1 + L2 * std::cos(q3));
  };
  const double hold = 2.0, end = std::max(o.seconds, hold + 12.0);
  std::printf("gait   scripted %s, %.2f Hz, duty %.2f, stroke %.3f m, lift %.3f m, stance height %.3f m, %s:\n",
              o.gait.c_str(), o.freq, o.duty, o.stroke, o.lift, o.height, o.urdf.c_str());
  for (int seed = 0; seed < o.seeds; ++seed) {
    const PlantParams p = params_with(o.substeps);
    Plant plant(o.urdf, p, terrain_with(), 60.0, hold);
    const double shift = static_cast<double>(seed) / o.seeds;  // the landing phase
    const long ticks = std::lround(end * 60.0);
    double xa = 0, ya = 0, yaw_a = 0, yaw = 0, yaw_prev = 0, fall_t = -1;
    std::array<double, kLegs> peak{}, sum_peak{};
    std::array<int, kLegs> swings{};
    PlantSensors s = plant.sensors();
    for (long k = 0; k < ticks; ++k) {
      const double t = static_cast<double>(k) / 60.0;
      std::array<LegSetPoint, kLegs> sp{};
      for (int l = 0; l < kLegs; ++l) {
        const double u = std::fmod(o.freq * t + (*lag)[static_cast<std::size_t>(l)] + shift + 10.0, 1.0);
        double x, z = -o.height;
        if (u < o.duty) {
          x = o.x0 + o.stroke * (0.5 - u / o.duty);
        } else {
          const double w = (u - o.duty) / (1 - o.duty);
          x = o.x0 + o.stroke * (0.5 * (1 - std::cos(kPi * w)) - 0.5);
          z += o.lift * std::sin(kPi * w) * std::sin(kPi * w);  // lifts and lands with zero vertical speed
        }
        double q2 = 0, q3 = 0;
        ik(x, z, q2, q3);
        sp[static_cast<std::size_t>(l)] = {{o.hip1, q2, q3}};
      }
      s = plant.step(sp);
      double dy = s.body.yaw - yaw_prev;
      dy -= 2 * kPi * std::round(dy / (2 * kPi));
      yaw += dy;
      yaw_prev = s.body.yaw;
      const bool down = std::abs(s.body.roll) > 0.5 || std::abs(s.body.pitch) > 0.5 || s.body.z < 0.1;
      if (fall_t < 0 && down) fall_t = s.t;
      if (k == ticks - 600) xa = s.body.x, ya = s.body.y, yaw_a = yaw;
      if (k > ticks - 600)
        for (std::size_t l = 0; l < kLegs; ++l) {
          if (!s.legs[l].contact) peak[l] = std::max(peak[l], s.legs[l].foot_height);
          else if (peak[l] > 0) sum_peak[l] += peak[l], ++swings[l], peak[l] = 0;
        }
    }
    std::printf("  landing phase %.2f: speed %.3f m/s (x), lateral drift %+.3f m, heading change %+.3f rad over the "
                "last 10 s; %s; mean swing clearance (mm)",
                shift, (s.body.x - xa) / 10.0, s.body.y - ya, yaw - yaw_a,
                fall_t < 0 ? "no fall" : ("FELL at " + std::to_string(fall_t) + " s").c_str());
    for (std::size_t l = 0; l < kLegs; ++l)
      std::printf(" %s %.0f", kLegNames[l], swings[l] ? 1e3 * sum_peak[l] / swings[l] : 0.0);
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  bool seconds_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "plant_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--mode") o.mode = next();
    else if (a == "--seconds") { o.seconds = std::atof(next().c_str()); seconds_given = true; }
    else if (a == "--runs") o.runs = std::atoi(next().c_str());
    else if (a == "--substeps") o.substeps = std::atoi(next().c_str());
    else if (a == "--urdf") o.urdf = next();
    else if (a == "--gait") o.gait = next();
    else if (a == "--freq") o.freq = std::atof(next().c_str());
    else if (a == "--duty") o.duty = std::atof(next().c_str());
    else if (a == "--stroke") o.stroke = std::atof(next().c_str());
    else if (a == "--lift") o.lift = std::atof(next().c_str());
    else if (a == "--height") o.height = std::atof(next().c_str());
    else if (a == "--hip1") o.hip1 = std::atof(next().c_str());
    else if (a == "--x0") o.x0 = std::atof(next().c_str());
    else if (a == "--seeds") o.seeds = std::atoi(next().c_str());
    else if (a == "--params") {
      std::printf("%s%s", plant_param_table().describe().c_str(), terrain_param_table().describe().c_str());
      return 0;
    }
    else if (a == "--set") {
      const std::string kv = next();
      const auto eq = kv.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "plant_bench: --set wants key=value (a plant parameter), got '%s'\n", kv.c_str());
        return 2;
      }
      o.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    else {
      std::fprintf(stderr, "usage: plant_bench [--mode stand|trot|clean|accuracy|gait|all] [--seconds S] [--runs N] "
                           "[--substeps N] [--urdf PATH] [--set key=value]... [--gait trot|walk|pace --freq HZ "
                           "--duty D --stroke M --lift M --height M --hip1 RAD --x0 M --seeds N] | --params\n");
      return a == "--help" ? 0 : 2;
    }
  }
  (void)seconds_given;
  if (o.runs < 1 || !(o.seconds > 0)) {
    std::fprintf(stderr, "plant_bench: --runs must be >= 1 and --seconds > 0\n");
    return 2;
  }
  g_options = o;
  try {
    if (o.mode == "stand" || o.mode == "all") report_rtf(o, false);
    if (o.mode == "trot" || o.mode == "all") report_rtf(o, true);
    if (o.mode == "clean" || o.mode == "all") report_clean(o);
    if (o.mode == "accuracy" || o.mode == "all") report_accuracy(o);
    if (o.mode == "gait") report_gait(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plant_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
