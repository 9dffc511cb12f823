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
  # The time-limit property tests read each step's own clock: they run alone (RUN_SERIAL), so
  # that another test on the other core cannot stretch a step past its slack.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*TimeLimitHolds*" PROPERTIES TIMEOUT 300)
  if(name STREQUAL "test_safety" OR name STREQUAL "test_sampling")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "*TimeLimitHolds*"
                         PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  endif()
endfunction()

eisp_add_test(test_model test_refinement.cpp test_tracking.cpp test_energy_split.cpp test_product_dag.cpp test_rewards.cpp)
eisp_add_test(test_planners test_planner_contract.cpp)
eisp_add_test(test_mission test_mission.cpp test_external.cpp)
eisp_add_test(test_policies test_policies.cpp)
eisp_add_test(test_sampling test_sampling.cpp)
eisp_add_test(test_io test_scenario_io.cpp test_cli.cpp)
eisp_add_test(test_oracle test_oracle.cpp test_generator.cpp)
eisp_add_test(test_evaluation test_evaluation.cpp test_report_csv.cpp)
eisp_add_test(test_milp test_milp.cpp)
eisp_add_test(test_bnb test_bnb.cpp test_route_anneal.cpp)
eisp_add_test(test_worker_pool test_worker_pool.cpp)
eisp_add_test(test_child_process test_child_process.cpp test_process_times.cpp)
eisp_add_test(test_horizon test_horizon.cpp)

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

# The Python module (SPEC §8): pytest (Debian's python3-pytest) on tests/python/, one CTest test
# per file, with the module from build/python and fixtures as for the C++ tests.
if(TARGET eisp_python)
  set(EISP_PYTEST ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider)
  set(EISP_PYTEST_ENV
    "PYTHONPATH=${EISP_PYTHON_DIR}" "PYTHONDONTWRITEBYTECODE=1" "EISP_BINARY=$<TARGET_FILE:eisp_cli>"
    "EISP_SCENARIOS=${PROJECT_SOURCE_DIR}/scenarios" "EISP_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data"
    "EISP_DOCS=${PROJECT_SOURCE_DIR}/docs")
  foreach(file test_api test_run_matches_cli test_external test_gil)
    add_test(NAME python_${file} COMMAND ${EISP_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/python/${file}.py)
    set_tests_properties(python_${file} PROPERTIES TIMEOUT 600 ENVIRONMENT "${EISP_PYTEST_ENV}")
  endforeach()
  # `import eisp` from an empty folder, for the python3 on PATH and /usr/bin/python3 (after
  # scripts/python_install.sh, which the README's commands run).
  add_test(NAME python_installed COMMAND ${EISP_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/python_installed)
  set_tests_properties(python_installed PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONDONTWRITEBYTECODE=1;EISP_PYTHON_DIR=${EISP_PYTHON_DIR};EISP_SCENARIOS=${PROJECT_SOURCE_DIR}/scenarios")
endif()
# The installed CMake package and examples/robot_loop built against it (not under sanitizers:
# the example is built without them).
if(NOT EISP_SANITIZE)
  add_test(NAME package_robot_loop
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/robot_loop_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            $<TARGET_FILE:eisp_cli> ${CMAKE_CURRENT_BINARY_DIR}/package)
  set_tests_properties(package_robot_loop PROPERTIES TIMEOUT 600)
endif()
