#include "scenario/security_params.hpp"

namespace neuroloco {

const ParamTable<SecurityParams>& security_param_table() {
  using S = SecurityParams;
  static const ParamTable<S> table{
      "security",
      {
          {"enabled", &S::enabled, 0, 0, 1, "bool",
           "DDS Security for DDS runs (off by default, docs/security.md says why): each process authenticated by its certificate, allowed only its own topics, "
           "everything encrypted (docs/security.md); no effect in-process"},
      }};
  return table;
}

}  // namespace neuroloco
