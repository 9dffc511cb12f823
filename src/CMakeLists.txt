# The eisp library. The folders follow the data path: model (what the world is made of) ->
# world (truth, rules, the online loop) <-> policies (who decides) -> planning (the paper's machinery) -> planners (its
# backends), with evaluation and io on top. render/ is a library of its own.
add_library(eisp
  rng.cpp
  process_times.cpp
  model/grid.cpp
  model/refinement.cpp
  model/scenario.cpp
  model/environment.cpp
  model/tracking_model.cpp
  model/observation.cpp
  planning/planner_options.cpp
  planning/option_overrides.cpp
  planning/energy_split.cpp
  planning/product_dag.cpp
  planning/rewards.cpp
  planning/coverage.cpp
  planning/planner.cpp
  planning/horizon.cpp
  planning/planners/brute_force_planner.cpp
  planning/planners/milp_planner.cpp
  planning/planners/bnb_planner.cpp
  planning/planners/route_anneal.cpp
  planning/planners/bnb_bound.cpp
  planning/planners/huge_pages.cpp
  planning/planners/worker_pool.cpp
  planning/planners/child_process.cpp
  planning/planners/bnb_runtime_instances.cpp
  world/world.cpp
  world/sensor.cpp
  world/mission.cpp
  policies/policy_registry.cpp
  policies/eisp_policy.cpp
  policies/eisp_adaptive_policy.cpp
  policies/greedy_policy.cpp
  policies/belief.cpp
  policies/full_information.cpp
  policies/hindsight_policy.cpp
  policies/pomcp_search.cpp
  policies/pomcp_policy.cpp
  io/scenario_io.cpp
  io/trace_io.cpp
  io/atomic_file.cpp
  evaluation/oracle.cpp
  evaluation/oracle_milp.cpp
  evaluation/oracle_io.cpp
  evaluation/scenario_generator.cpp
  evaluation/evaluation.cpp
  evaluation/evaluation_cases.cpp
  evaluation/evaluation_report.cpp
  evaluation/evaluation_io.cpp
)
target_include_directories(eisp PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(eisp PRIVATE ${EISP_WARNINGS})
# The descent's trial DP rounds upward (bnb_bound.cpp): nothing there may assume round-to-nearest.
set_source_files_properties(planning/planners/bnb_bound.cpp PROPERTIES COMPILE_OPTIONS -frounding-math)
# Position-independent, so that the Python module (a shared object) can link the static library.
set_target_properties(eisp PROPERTIES POSITION_INDEPENDENT_CODE ON)
# CBC's headers are third-party: include them as system headers so our -Werror does not apply.
target_include_directories(eisp SYSTEM PRIVATE ${CBC_INCLUDE_DIRS})
# CBC is private (no public header includes it). Installed, eispConfig.cmake finds it again with
# pkg-config, because users of the static library link it (cmake/eispConfig.cmake.in).
target_link_libraries(eisp PRIVATE $<BUILD_INTERFACE:PkgConfig::CBC> PUBLIC nlohmann_json::nlohmann_json)
add_subdirectory(render)
