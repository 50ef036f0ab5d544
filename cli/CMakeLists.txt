# cli/: the stickslip program. Only wiring and formatting; the numbers come from the library.
add_executable(stickslip_cli
  main.cpp
  scene.cpp
  numbers.cpp
  output.cpp
  output_file.cpp
  progress.cpp
  plot.cpp
  plot_labels.cpp
  plot_text.cpp
  structure_colours.cpp
  plot_regions.cpp
  simulate_command.cpp
  simulation_output.cpp
  solve_command.cpp
  system_solve.cpp
  system_plot.cpp
  orbit_output.cpp
  continue_command.cpp
  branch_output.cpp
  atlas_command.cpp
  atlas_output.cpp
  sweep_command.cpp
  sweep_output.cpp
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
target_link_libraries(stickslip_cli PRIVATE stickslip CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_options(stickslip_cli PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>)
install(TARGETS stickslip_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
