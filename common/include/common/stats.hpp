// Percentiles of timing samples, one definition for every figure the project reports (summary.json's loop_us and
// latency percentiles, the simulator's tick jitter, the benches).
#pragma once

#include <vector>

namespace neuroloco {

// The p-th percentile (p in [0, 100]) of `v`, linearly interpolated between the closest ranks (p 0 is the minimum,
// p 100 the maximum); NaN for no samples.
double percentile(std::vector<double> v, double p);

}  // namespace neuroloco
