# solvers/: Newton, Ceres and NLopt drivers; continuation; events; atlas.
add_library(stickslip_solvers
  newton.cpp
  arclength.cpp
  ceres_solver.cpp
  stability.cpp
  seeding.cpp
  solve.cpp
  events.cpp
  continuation.cpp
  atlas.cpp
  cascades.cpp
  sweep.cpp
  system_sweep.cpp
  system_atlas.cpp
  workers.cpp
  event_curve.cpp
  regions.cpp
  sliding_branch.cpp
  system_orbit.cpp
  system_continuation.cpp
  no_contact.cpp
  no_contact_branch.cpp
  self_excited_atlas.cpp
  lyapunov.cpp
  basins.cpp
  orbit_measures.cpp
  system_orbit_measures.cpp
  switching.cpp)
add_library(stickslip::solvers ALIAS stickslip_solvers)
target_include_directories(stickslip_solvers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(stickslip_solvers PUBLIC stickslip_structures Threads::Threads PRIVATE Ceres::ceres NLopt::nlopt)
target_compile_options(stickslip_solvers PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>)
set_target_properties(stickslip_solvers PROPERTIES EXPORT_NAME solvers)

