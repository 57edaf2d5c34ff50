// DDS Security of a run: the scenario's section `security` (declared once, in security_params.cpp). What it
// secures and how is docs/security.md; the participant's side is common/security.hpp.
#pragma once

#include "common/params.hpp"

namespace neuroloco {

// Aligned as a double: the parameter table's accessors (params.hpp) are compiled for every field kind, and GCC 12
// warns (-Warray-bounds) of the double and int accesses into a struct smaller than those, although never made.
struct alignas(double) SecurityParams {
  bool enabled;  // DDS runs: every participant authenticated, access controlled and encrypted
};

const ParamTable<SecurityParams>& security_param_table();  // section "security"

}  // namespace neuroloco
