// The compact MILP of the coverage problem on the product DAG, solved by COIN-OR CBC
// (paper Eq. (4)).
#pragma once

#include "eisp/planning/planner.h"

namespace eisp {

class MilpPlanner final : public Planner {
 public:
  std::string_view name() const override { return "milp"; }
  PlanResult solve(const PlanRequest& request) override;
};

}  // namespace eisp
