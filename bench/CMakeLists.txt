# Benchmarks (Google Benchmark). Run: build/<preset>/bench/airsusp_bench, or `make bench`.
find_package(benchmark REQUIRED)
add_executable(airsusp_bench simulation_bench.cpp)
target_link_libraries(airsusp_bench PRIVATE airsusp::core benchmark::benchmark airsusp_warnings)

# The benchmark program must at least run (no timing is checked).
if(AIRSUSP_BUILD_TESTS)
  add_test(NAME bench.smoke COMMAND airsusp_bench --benchmark_filter=run/test2_bump_5cm/active
                                    --benchmark_min_time=0.01)
endif()
