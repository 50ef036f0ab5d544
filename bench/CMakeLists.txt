# Google Benchmark programs for the speed bars the issues name. Run: build/bench/bench_physics
find_package(benchmark REQUIRED)
function(stickslip_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE stickslip benchmark::benchmark)
endfunction()
stickslip_bench(bench_physics)
stickslip_bench(bench_solve)
stickslip_bench(bench_continuation)
