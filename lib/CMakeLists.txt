# lib/: the physics. Knows nothing of structures or solvers.
add_library(stickslip_physics
  parameters.cpp
  flow.cpp
  numeric_flow.cpp
  force_criteria.cpp
  flight_map.cpp
  stick_map.cpp
  simulator.cpp
  section.cpp
  sliding.cpp
  linear_system.cpp
  linear_flow.cpp
  system_simulator.cpp)
add_library(stickslip::physics ALIAS stickslip_physics)
target_include_directories(stickslip_physics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stickslip_physics PUBLIC Eigen3::Eigen PRIVATE Boost::headers)
target_compile_options(stickslip_physics PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>)
set_target_properties(stickslip_physics PROPERTIES EXPORT_NAME physics OUTPUT_NAME stickslip_physics)
# Boost.Odeint's Fehlberg stepper copies members it has not initialised yet (harmless: they are
# written before they are read); its warnings are not ours.
set_source_files_properties(numeric_flow.cpp PROPERTIES COMPILE_OPTIONS "-Wno-uninitialized;-Wno-maybe-uninitialized")
