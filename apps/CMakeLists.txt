add_executable(eisp_cli
  main.cpp
  commands/planner_flags.cpp
  commands/run_command.cpp
  commands/plan_command.cpp
  commands/bench_command.cpp
  commands/oracle_command.cpp
  commands/generate_command.cpp
  commands/evaluate_command.cpp
  commands/merge_command.cpp
  commands/evaluation_output.cpp
  commands/output_paths.cpp
  commands/render_command.cpp
  commands/replay_command.cpp
  commands/options_command.cpp
)
set_target_properties(eisp_cli PROPERTIES OUTPUT_NAME eisp RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(eisp_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(eisp_cli PRIVATE ${EISP_WARNINGS})
target_link_libraries(eisp_cli PRIVATE eisp eisp_render CLI11::CLI11)
target_compile_definitions(eisp_cli PRIVATE EISP_VERSION="${PROJECT_VERSION}")
# CLI11 and nlohmann/json are header-only and most of a command file's compile time: parsed once
# (docs/design.md 28).
target_precompile_headers(eisp_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
