// Leg names and order, the same everywhere: right front, right hind, left front, left hind.
#pragma once

#include <array>
#include <optional>
#include <string>

namespace neuroloco {

constexpr int kLegCount = 4;
constexpr std::array<const char*, kLegCount> kLegNames{"RF", "RH", "LF", "LH"};
enum Leg : int { RF = 0, RH = 1, LF = 2, LH = 3 };  // indices into kLegNames

// The index of a leg name ("RF" -> 0), or nothing.
inline std::optional<int> leg_index(const std::string& name) {
  for (int i = 0; i < kLegCount; ++i)
    if (name == kLegNames[static_cast<std::size_t>(i)]) return i;
  return std::nullopt;
}

inline bool is_hind(int leg) { return leg == RH || leg == LH; }

inline const char* leg_name(int i) { return kLegNames.at(static_cast<std::size_t>(i)); }

}  // namespace neuroloco
