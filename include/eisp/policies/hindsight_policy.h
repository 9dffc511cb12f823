// Hindsight optimisation (SPEC §7 "hindsight"; determinisation): at each arrival, K worlds drawn
// from the knowledge, each solved with the exact mid-mission F.I. after every first action
// (service here or not, and each legal move), and the action with the best mean value taken.
// One energy pool.
#pragma once

#include <functional>

#include "eisp/policies/belief.h"
#include "eisp/policies/full_information.h"
#include "eisp/policies/policy.h"

namespace eisp {

class HindsightPolicy final : public Policy {
 public:
  // Sample k's ground truth per cell at the world's state; the default draws it from the
  // knowledge with sample_rng(seed, t, k). Tests give the true world instead.
  using Sampler = std::function<std::vector<SymbolId>(const World& world, int k)>;

  explicit HindsightPolicy(const Scenario& scenario, Sampler sampler = {});

  std::string_view name() const override { return "hindsight"; }
  nlohmann::json options() const override;
  bool service(const World& world) override;
  Decision decide(const World& world) override;

  // One first action: service the target here (or not), then move to `next`.
  struct Action {
    bool service = false;
    CellId next = kNoCell;
  };
  // The mean value of each action over the samples of the last decision (reward of the service
  // included), in the order the actions were considered; samples used, and whether the time
  // limit cut them short.
  struct Evaluation {
    std::vector<Action> actions;
    std::vector<double> value;
    int samples = 0;
    bool at_limit = false;
  };
  const Evaluation& last_evaluation() const { return last_; }

 private:
  Evaluation evaluate(const World& world, bool may_service) const;
  Action best(const World& world, const Evaluation& evaluation) const;
  std::vector<SymbolId> draw(const World& world, int k) const;

  const Scenario* scenario_;
  Sampler sampler_;
  BeliefSampler belief_;
  GoalAvoidingDistances distances_;
  int samples_;
  double time_per_step_s_;
  std::uint64_t seed_;
  Evaluation last_;
  int decided_t_ = -1;  // the arrival whose evaluation service() made
  Action decided_;
};

}  // namespace eisp
