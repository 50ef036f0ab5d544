# cli/: the stickslip program. Only wiring and formatting; the numbers come from the library.
# The scene reading, formatting and figure sources that the Python module and the figure tests
# use too: compiled once, as a static library (position-independent, so the module links it).
add_library(stickslip_cli_format STATIC
  scene.cpp
  numbers.cpp
  output.cpp
  output_file.cpp
  progress.cpp
  plot.cpp
  plot_labels.cpp
  plot_text.cpp
  structure_colours.cpp
  branch_output.cpp
  atlas_output.cpp
  sweep_output.cpp
  orbit_output.cpp
  simulation_output.cpp)
target_include_directories(stickslip_cli_format PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickslip_cli_format PUBLIC stickslip CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_options(stickslip_cli_format PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>)

add_executable(stickslip_cli
  main.cpp
  plot_regions.cpp
  simulate_command.cpp
  solve_command.cpp
  system_solve.cpp
  system_plot.cpp
  continue_command.cpp
  atlas_command.cpp
  sweep_command.cpp
  system_sweep.cpp
  system_atlas.cpp
  regions_command.cpp
  sliding_command.cpp
  lyapunov_command.cpp
  basins_command.cpp
  study_command.cpp
  no_contact_output.cpp
  self_excited_output.cpp)
set_target_properties(stickslip_cli PROPERTIES OUTPUT_NAME stickslip RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(stickslip_cli PRIVATE stickslip_cli_format)
target_compile_options(stickslip_cli PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>)
install(TARGETS stickslip_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
