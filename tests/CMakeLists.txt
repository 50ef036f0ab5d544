find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)

set(STICKSLIP_REFERENCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/reference)
set(STICKSLIP_EXAMPLES_DIR ${PROJECT_SOURCE_DIR}/examples)

# One Boost.Test executable per suite, each registered with ctest.
function(stickslip_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE stickslip Boost::unit_test_framework)
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK
    STICKSLIP_REFERENCE_DIR="${STICKSLIP_REFERENCE_DIR}" STICKSLIP_EXAMPLES_DIR="${STICKSLIP_EXAMPLES_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name} --log_level=message ${STICKSLIP_TEST_FILTER})
endfunction()
# The instrumented suites run 5 to 15 times slower: there the cases labelled "slow" (whole
# atlases and region maps, 50-digit references), which the Release suites run, are left out.
set(STICKSLIP_TEST_FILTER "")
if(STICKSLIP_SANITIZE)
  set(STICKSLIP_TEST_FILTER --run_test=!@slow)
endif()

stickslip_test(test_flow)
target_link_libraries(test_flow PRIVATE Ceres::ceres)
stickslip_test(test_maps)
stickslip_test(test_grammar)
stickslip_test(test_simulator)
stickslip_test(test_self_excited)
# The figures' label placement, a pure part of cli/ (stickslip_cli_format).
stickslip_test(test_plot_labels)
target_link_libraries(test_plot_labels PRIVATE stickslip_cli_format)
# The progress line on a terminal (cli/progress.cpp, in stickslip_cli_format).
stickslip_test(test_progress)
target_link_libraries(test_progress PRIVATE stickslip_cli_format)

# The libFuzzer targets (structure parser, scene and run files, restart files) are built and run
# in the sanitized build (STICKSLIP_SANITIZE with clang, scripts/sanitize), for a fixed time each.
if(STICKSLIP_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  foreach(target structure scene restart)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE stickslip)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus_${target})
  endforeach()
  set(fuzz_args -max_total_time=${STICKSLIP_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1)
  add_test(NAME fuzz_structure_parser
    COMMAND fuzz_structure ${fuzz_args} -max_len=1200 ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus_structure ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
  add_test(NAME fuzz_scene_files
    COMMAND fuzz_scene ${fuzz_args} -max_len=4096 -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/scene.dict
            ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus_scene ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus-scene)
  add_test(NAME fuzz_restart_files
    COMMAND fuzz_restart ${fuzz_args} -max_len=8192 -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/restart.dict
            ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus_restart ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus-restart)
elseif(NOT STICKSLIP_SANITIZE)
  # Without the sanitized build, the parser's fuzzer alone, built with Debian's clang and run for a
  # fixed time by ctest (the scene and restart fuzzers need the whole library built with clang).
  find_program(STICKSLIP_CLANGXX NAMES clang++-14 clang++)
  if(STICKSLIP_CLANGXX)
    set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_structure)
    set(fuzz_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_structure.cpp
                 ${PROJECT_SOURCE_DIR}/structures/grammar.cpp ${PROJECT_SOURCE_DIR}/structures/structure.cpp)
    add_custom_command(OUTPUT ${fuzz_bin}
      COMMAND ${STICKSLIP_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
              -I${PROJECT_SOURCE_DIR}/lib -I${PROJECT_SOURCE_DIR}/structures
              ${fuzz_src} -o ${fuzz_bin}
      DEPENDS ${fuzz_src} ${PROJECT_SOURCE_DIR}/structures/stickslip/grammar.hpp ${PROJECT_SOURCE_DIR}/structures/stickslip/structure.hpp
      COMMENT "Building the structure-parser fuzzer with clang")
    add_custom_target(fuzz_structure ALL DEPENDS ${fuzz_bin})
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
    add_test(NAME fuzz_structure_parser
      COMMAND ${fuzz_bin} -max_total_time=20 -max_len=1200 -timeout=5 -rss_limit_mb=2048 -print_final_stats=1
              ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
  else()
    message(WARNING "clang++ not found: the parser fuzzer is not built (install clang and libclang-rt-14-dev)")
  endif()
endif()
stickslip_test(test_equations)
stickslip_test(test_solve)
stickslip_test(test_lyapunov)
stickslip_test(test_basins)
stickslip_test(test_cli)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>" STICKSLIP_VERSION_TEXT="${PROJECT_VERSION}")
add_dependencies(test_cli stickslip_cli)
stickslip_test(test_continuation)
stickslip_test(test_atlas)
stickslip_test(test_regions)

# The engine's outputs on the paper's scene, before and after a change (tests/reference/engine/).
add_executable(make_engine_reference make_engine_reference.cpp)
target_link_libraries(make_engine_reference PRIVATE stickslip)
target_include_directories(make_engine_reference PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
stickslip_test(test_identical_outputs)
target_compile_definitions(test_identical_outputs PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>")
add_dependencies(test_identical_outputs stickslip_cli)
stickslip_test(test_engine_cli)
target_compile_definitions(test_engine_cli PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>")
add_dependencies(test_engine_cli stickslip_cli)
stickslip_test(test_numeric_flow)
target_link_libraries(test_numeric_flow PRIVATE Boost::headers)
# The 50-digit references of the numeric-flow measurements (bench/integrators, bench/numeric_trade).
stickslip_test(test_ref50_orbit)
target_link_libraries(test_ref50_orbit PRIVATE Boost::headers)
stickslip_test(test_models)
stickslip_test(test_models_cli)
target_link_libraries(test_models_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_models_cli PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>")
add_dependencies(test_models_cli stickslip_cli)
stickslip_test(test_self_excited_cli)
target_link_libraries(test_self_excited_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_self_excited_cli PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>")
add_dependencies(test_self_excited_cli stickslip_cli)
# Restarts from every label of the program's outputs, and the README's usage lines run as written.
stickslip_test(test_restart_cli)
target_link_libraries(test_restart_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_restart_cli PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>"
  STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_restart_cli stickslip_cli)
stickslip_test(test_io)
target_compile_options(test_io PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(test_io PRIVATE STICKSLIP_VERSION="${PROJECT_VERSION}")

if(NOT STICKSLIP_SANITIZE)  # the consumer builds without the sanitizers
  # A separate CMake project finds the build tree (export(EXPORT) in cmake/Install.cmake), and an
  # install of it, builds the guide's example against each and runs it on the example run file.
  set(consumer_args -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCXX=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      -DRUN_FILE=${PROJECT_SOURCE_DIR}/examples/run/p201.toml)
  add_test(NAME test_consumer
    COMMAND ${CMAKE_COMMAND} ${consumer_args} -DBIN=${CMAKE_CURRENT_BINARY_DIR}/consumer -DPREFIX=${PROJECT_BINARY_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  add_test(NAME test_consumer_install
    COMMAND ${CMAKE_COMMAND} ${consumer_args} -DBIN=${CMAKE_CURRENT_BINARY_DIR}/consumer-install
            -DINSTALL_FROM=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/consumer-prefix
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(test_consumer test_consumer_install PROPERTIES
    PASS_REGULAR_EXPRESSION "up: flight-vanishing at omega = 80.21023257" RESOURCE_LOCK consumer)
endif()
add_test(NAME test_guide_example
  COMMAND ${CMAKE_COMMAND} -DGUIDE=${PROJECT_SOURCE_DIR}/docs/guide.md -DMAIN=${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/guide.cmake)
# Claims re-followed by the simulator on random scenes of every model (test_claims.cpp).
stickslip_test(test_claims)
# The program under random arguments (test_argument_fuzz.cpp).
stickslip_test(test_argument_fuzz)
target_link_libraries(test_argument_fuzz PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_argument_fuzz PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>")
add_dependencies(test_argument_fuzz stickslip_cli)
stickslip_test(test_linear_system)
stickslip_test(test_system_orbit)
stickslip_test(test_ndof_cli)
target_link_libraries(test_ndof_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_ndof_cli PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>")
add_dependencies(test_ndof_cli stickslip_cli)
stickslip_test(test_system_continuation)

# The figures' text and legends, and the atlas's figure options (cli/plot_text.cpp, in stickslip_cli_format).
stickslip_test(test_figures)
target_link_libraries(test_figures PRIVATE stickslip_cli_format)
target_link_libraries(test_figures PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_figures PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip_cli>")
add_dependencies(test_figures stickslip_cli)
