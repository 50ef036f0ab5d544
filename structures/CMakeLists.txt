# structures/: the grammar (text <-> Structure), the compiled equations, admissibility.
add_library(stickslip_structures
  grammar.cpp
  structure.cpp
  equation_system.cpp
  shooting.cpp
  admissibility.cpp
  rewrite.cpp
  no_contact_system.cpp
  joint_word.cpp)
add_library(stickslip::structures ALIAS stickslip_structures)
target_include_directories(stickslip_structures PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stickslip_structures PUBLIC stickslip_physics PRIVATE Boost::headers Ceres::ceres)
target_compile_options(stickslip_structures PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>)
set_target_properties(stickslip_structures PROPERTIES EXPORT_NAME structures)
