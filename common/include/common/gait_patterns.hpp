// The named gaits as relative phases of RH, LF, LH to RF (cycles, from stance onsets): one table for the gait
// analysis, which names a measured gait by the nearest pattern, and for the patterned CPG starts
// (cpg_start: trot, ...), which put each leg where the pattern has it.
#pragma once

#include <array>
#include <cstddef>

namespace neuroloco {

enum class GaitName { Trot, Pace, Bound, Pronk, LateralSequenceWalk, DiagonalSequenceWalk, Irregular };
const char* to_string(GaitName name);  // "trot", "pace", "bound", "pronk", "lateral_sequence_walk", ...
struct GaitPattern {
  GaitName name;
  std::array<double, 3> phase;  // RH, LF, LH relative to RF
};
// trot (0.5, 0.5, 0), pace (0, 0.5, 0.5), bound (0.5, 0, 0.5), pronk (0, 0, 0),
// lateral sequence walk (0.75, 0.5, 0.25): each hind leg's onset leads its ipsilateral fore's by 0.25 cycle;
// diagonal sequence walk (0.25, 0.5, 0.75): each hind leg's onset follows its ipsilateral fore's by 0.25 cycle.
constexpr std::size_t kGaitPatternCount = 6;  // every name but Irregular
const std::array<GaitPattern, kGaitPatternCount>& gait_patterns();
// The pattern of a named gait (Irregular has none: throws std::out_of_range).
const GaitPattern& gait_pattern(GaitName name);

}  // namespace neuroloco
