# Google Benchmark programs for the speed bars the issues name. Run: build/bench/bench_physics
find_package(benchmark REQUIRED)
function(stickslip_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE stickslip benchmark::benchmark)
endfunction()
stickslip_bench(bench_physics)
stickslip_bench(bench_solve)
stickslip_bench(bench_continuation)
stickslip_bench(bench_atlas)
stickslip_bench(bench_regions)
# Not a benchmark: the flows' accuracy against the 50-digit reference of the tests (docs/numerics.md).
add_executable(flow_accuracy flow_accuracy.cpp)
target_include_directories(flow_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(flow_accuracy PRIVATE stickslip)
stickslip_bench(bench_numeric_flow)
# Issue 10's integrator comparison (docs/numerics.md): odeint's steppers always; SUNDIALS CVODES
# only where SUNDIALS is installed (libsundials-dev; not in scripts/setup, so CI builds without it).
find_package(SUNDIALS QUIET CONFIG)
stickslip_bench(integrators)
target_include_directories(integrators PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(integrators PRIVATE Boost::headers)
if(SUNDIALS_FOUND AND TARGET SUNDIALS::cvodes_shared)
  target_link_libraries(integrators PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                        SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
  target_compile_definitions(integrators PRIVATE STICKSLIP_HAVE_CVODES)
  message(STATUS "bench/integrators: with SUNDIALS CVODES ${SUNDIALS_VERSION}")
else()
  message(STATUS "bench/integrators: SUNDIALS not found, CVODES left out")
endif()
# Not a benchmark: issue 10's speed/accuracy trade of the numeric flow (scripts/numeric-trade).
add_executable(numeric_trade numeric_trade.cpp)
target_include_directories(numeric_trade PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(numeric_trade PRIVATE stickslip Boost::headers)
