// Monte-Carlo tree search over belief histories (SPEC §7 "pomcp"; Silver and Veness, NeurIPS
// 2010): a new search from the real knowledge at every arrival (pomcp_search.h), then its best
// action. One energy pool.
#pragma once

#include "eisp/policies/policy.h"
#include "eisp/policies/pomcp_search.h"

namespace eisp {

class PomcpPolicy final : public Policy {
 public:
  explicit PomcpPolicy(const Scenario& scenario);

  std::string_view name() const override { return "pomcp"; }
  nlohmann::json options() const override;
  bool service(const World& world) override;
  Decision decide(const World& world) override;

  // The search of the last decision (simulations run, root statistics).
  const PomcpSearch& last_search() const { return search_; }

 private:
  PomcpOptions options_;
  GoalAvoidingDistances distances_;
  PomcpSearch search_;
  int searched_t_ = -1;  // the arrival whose search service() made
  bool serviced_ = false;
  CellId move_ = kNoCell;
};

}  // namespace eisp
