find_package(GTest REQUIRED)
include(GoogleTest)

# eisp_add_test(NAME source...): one GoogleTest binary, registered with CTest test by test.
# Tests find fixtures through EISP_TEST_DATA and the scenarios through EISP_SCENARIOS, and the
# command-line tool through EISP_BINARY, never through the working directory.
function(eisp_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE eisp GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${EISP_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    EISP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    EISP_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios"
    EISP_BINARY="$<TARGET_FILE:eisp_cli>"
    EISP_PROJECT_VERSION="${PROJECT_VERSION}"
    EISP_DOCS="${PROJECT_SOURCE_DIR}/docs")
  add_dependencies(${name} eisp_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

eisp_add_test(test_model test_refinement.cpp test_tracking.cpp test_energy_split.cpp test_product_dag.cpp test_rewards.cpp)
eisp_add_test(test_planners test_planner_contract.cpp)
eisp_add_test(test_mission test_mission.cpp)
eisp_add_test(test_policies test_policies.cpp)
eisp_add_test(test_sampling test_sampling.cpp)
eisp_add_test(test_io test_scenario_io.cpp test_cli.cpp)
eisp_add_test(test_oracle test_oracle.cpp test_generator.cpp)
eisp_add_test(test_evaluation test_evaluation.cpp test_report_csv.cpp)
eisp_add_test(test_milp test_milp.cpp)
eisp_add_test(test_bnb test_bnb.cpp)

# Pictures, plots and the replay page.
eisp_add_test(test_render test_render.cpp)
eisp_add_test(test_errors test_errors.cpp)
eisp_add_test(test_safety test_safety.cpp)
target_link_libraries(test_render PRIVATE eisp_render)
# Opens `eisp replay`'s page in headless Chromium (Debian's chromium, see scripts/setup.sh).
add_test(NAME replay_browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_browser_test.sh $<TARGET_FILE:eisp_cli>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/trace_small.json ${CMAKE_CURRENT_BINARY_DIR}/browser 16 4)
add_test(NAME replay_browser_pooled
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_browser_test.sh $<TARGET_FILE:eisp_cli>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/trace_pooled.json ${CMAKE_CURRENT_BINARY_DIR}/browser_pooled 16 4)
# Scenarios whose names are markup: `eisp run --trace`, then the page must run none of them.
add_test(NAME replay_browser_names
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_names_test.sh $<TARGET_FILE:eisp_cli>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/names ${CMAKE_CURRENT_BINARY_DIR}/browser_names)
set_tests_properties(replay_browser replay_browser_pooled replay_browser_names PROPERTIES TIMEOUT 300)
# Cluster runs (SPEC §9) on a real single-node SLURM that the test starts and stops (as root).
add_test(NAME slurm_cluster
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_cluster_test.sh $<TARGET_FILE:eisp_cli>
          ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties(slurm_cluster PROPERTIES TIMEOUT 300)
