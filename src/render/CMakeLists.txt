# eisp_render: pictures, plots and the replay page, drawn from trace JSON only, so it links
# neither the planner library nor CBC.
add_library(eisp_render STATIC
  trace.cpp
  colour_map.cpp
  reward_format.cpp
  nice_ticks.cpp
  output_file.cpp
  canvas.cpp
  marks.cpp
  step_panel.cpp
  panel_key.cpp
  mission_figures.cpp
  sha256.cpp
  replay_template.cpp
  replay_page.cpp
  plot_frame.cpp
  regret_plot.cpp
  runtime_plot.cpp
)
target_include_directories(eisp_render PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(eisp_render PRIVATE ${EISP_WARNINGS})
target_link_libraries(eisp_render PUBLIC nlohmann_json::nlohmann_json PkgConfig::CAIRO)
