// Where a mission's observations come from (SPEC §8): the simulated sensor reads the scenario's
// hidden environment; a caller's perception is the other source (Mission::arrive(Observation)).
#pragma once

#include "eisp/model/environment.h"
#include "eisp/model/observation.h"

namespace eisp {

// Where observations come from.
class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual Observation observe(CellId robot) = 0;
};

// The scenario's hidden environment seen through the refinement: every free cell at distance
// u <= D shows s_u of its chain.
class SimulatedSensor final : public Sensor {
 public:
  SimulatedSensor(const Grid& grid, const Refinement& refinement, const Environment& environment)
      : grid_(&grid), refinement_(&refinement), environment_(&environment) {}
  Observation observe(CellId robot) override;

 private:
  const Grid* grid_;
  const Refinement* refinement_;
  const Environment* environment_;
};

}  // namespace eisp
