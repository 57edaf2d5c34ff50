#include "scenario/security_params.hpp"

namespace neuroloco {

const ParamTable<SecurityParams>& security_param_table() {
  using S = SecurityParams;
  static const ParamTable<S> table{
      "security",
      {
          {"enabled", &S::enabled, 1, 0, 1, "bool",
           "DDS Security for DDS runs (on by default; false to compare): each process authenticated by its certificate, allowed only its own topics, "
           "everything encrypted and signed (docs/security.md); no effect in-process"},
      }};
  return table;
}

}  // namespace neuroloco
