// Exhaustive enumeration of every plan: the reference the other backends are tested against.
// Exponential; for tiny instances only.
#pragma once

#include "eisp/planning/planner.h"

namespace eisp {

class BruteForcePlanner final : public Planner {
 public:
  std::string_view name() const override { return "brute"; }
  bool plans_horizons() const override { return true; }
  // Honours the node limit (counts enumerated product nodes) and the time limit.
  PlanResult solve(const PlanRequest& request) override;
};

}  // namespace eisp
