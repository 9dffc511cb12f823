add_library(eisp
  grid.cpp
  refinement.cpp
  rng.cpp
  planner_options.cpp
  scenario.cpp
  environment.cpp
  tracking_model.cpp
  energy_split.cpp
  product_dag.cpp
  rewards.cpp
  coverage.cpp
  planner.cpp
  planners/brute_force_planner.cpp
  planners/milp_planner.cpp
  planners/bnb_planner.cpp
  planners/bnb_bound.cpp
  planners/bnb_runtime_instances.cpp
  mission.cpp
  scenario_io.cpp
  trace_io.cpp
  atomic_file.cpp
  oracle.cpp
  oracle_milp.cpp
  scenario_generator.cpp
  evaluation.cpp
  evaluation_cases.cpp
  evaluation_report.cpp
  evaluation_io.cpp
)
target_include_directories(eisp PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(eisp PRIVATE ${EISP_WARNINGS})
# CBC's headers are third-party: include them as system headers so our -Werror does not apply.
target_include_directories(eisp SYSTEM PRIVATE ${CBC_INCLUDE_DIRS})
target_link_libraries(eisp PRIVATE PkgConfig::CBC PUBLIC nlohmann_json::nlohmann_json)
add_subdirectory(render)
