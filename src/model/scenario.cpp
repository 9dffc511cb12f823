#include "eisp/model/scenario.h"

#include <algorithm>
#include <limits>

namespace eisp {

int Scenario::target_index(SymbolId ground) const {
  for (std::size_t i = 0; i < targets.size(); ++i)
    if (targets[i].node == ground) return static_cast<int>(i);
  return -1;
}

double Scenario::min_service_energy() const {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& t : targets) m = std::min(m, static_cast<double>(t.service_energy));
  return m;
}

}  // namespace eisp
