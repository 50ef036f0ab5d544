cmake_minimum_required(VERSION 3.25)
project(stickslip VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Stick and non-stick periodic motions of forced oscillators with dry friction")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STICKSLIP_BUILD_TESTS "Build the Boost.Test suites" ${PROJECT_IS_TOP_LEVEL})
option(STICKSLIP_BUILD_CLI "Build the stickslip program" ON)
option(STICKSLIP_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(STICKSLIP_BUILD_PYTHON "Build the Python module (python/; needs pybind11-dev and python3-dev)" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer on every target, and (with clang) the libFuzzer
# targets of tests/fuzz, each run for STICKSLIP_FUZZ_SECONDS by ctest (scripts/sanitize).
option(STICKSLIP_SANITIZE "Build with ASan and UBSan, and the fuzzers (clang)" OFF)
set(STICKSLIP_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzzer runs under ctest")
if(STICKSLIP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)

add_subdirectory(lib)
add_subdirectory(structures)
add_subdirectory(solvers)
add_subdirectory(io)

# The umbrella target users link: stickslip::stickslip (every layer).
add_library(stickslip INTERFACE)
add_library(stickslip::stickslip ALIAS stickslip)
target_link_libraries(stickslip INTERFACE stickslip_io)
set_target_properties(stickslip PROPERTIES EXPORT_NAME stickslip)
if(STICKSLIP_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(STICKSLIP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# After tests/: its pytest files are ctest tests, and they run the program for comparison.
if(STICKSLIP_BUILD_PYTHON AND STICKSLIP_PYTHON_FOUND AND STICKSLIP_BUILD_CLI)
  add_subdirectory(python)
endif()
if(STICKSLIP_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/Install.cmake)
include(cmake/Docs.cmake)
