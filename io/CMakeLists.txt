# io/: what a study reads and writes: scene files (TOML), provenance, branches as JSON and CSV.
# The program's outputs are written by these, so a C++ user writes the same files.
add_library(stickslip_io
  scene.cpp
  system_scene.cpp
  provenance.cpp
  run.cpp
  branch_io.cpp
  region_io.cpp)
add_library(stickslip::io ALIAS stickslip_io)
target_include_directories(stickslip_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stickslip_io PUBLIC stickslip_solvers nlohmann_json::nlohmann_json PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(stickslip_io PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>)
set_target_properties(stickslip_io PROPERTIES EXPORT_NAME io)

# The version and the commit, regenerated at every build (the header changes only when they do).
set(version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/stickslip/version.hpp)
add_custom_target(stickslip_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${version_header} -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${version_header}
  COMMENT "Recording the commit")
add_dependencies(stickslip_io stickslip_version)
target_include_directories(stickslip_io PRIVATE $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
