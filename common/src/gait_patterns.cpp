#include "common/gait_patterns.hpp"

#include <stdexcept>
#include <string>

namespace neuroloco {

const char* to_string(GaitName name) {
  switch (name) {
    case GaitName::Trot: return "trot";
    case GaitName::Pace: return "pace";
    case GaitName::Bound: return "bound";
    case GaitName::Pronk: return "pronk";
    case GaitName::LateralSequenceWalk: return "lateral_sequence_walk";
    case GaitName::DiagonalSequenceWalk: return "diagonal_sequence_walk";
    case GaitName::Irregular: return "irregular";
  }
  return "irregular";
}

const std::array<GaitPattern, kGaitPatternCount>& gait_patterns() {
  static const std::array<GaitPattern, kGaitPatternCount> p = {{
      {GaitName::Trot, {0.5, 0.5, 0.0}},    // diagonal pairs in phase, lateral pairs in anti-phase
      {GaitName::Pace, {0.0, 0.5, 0.5}},    // lateral pairs in phase
      {GaitName::Bound, {0.5, 0.0, 0.5}},   // fore pair and hind pair each in phase, fore/hind anti-phase
      {GaitName::Pronk, {0.0, 0.0, 0.0}},   // all in phase
      {GaitName::LateralSequenceWalk, {0.75, 0.5, 0.25}},   // LH, LF, RH, RF a quarter cycle apart
      {GaitName::DiagonalSequenceWalk, {0.25, 0.5, 0.75}},  // LH, RF, RH, LF a quarter cycle apart
  }};
  return p;
}

const GaitPattern& gait_pattern(GaitName name) {
  for (const GaitPattern& p : gait_patterns())
    if (p.name == name) return p;
  throw std::out_of_range(std::string("no gait pattern for ") + to_string(name));
}

}  // namespace neuroloco
