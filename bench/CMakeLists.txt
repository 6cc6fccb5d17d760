# Benchmarks (Google Benchmark). Run: build/<preset>/bench/airsusp_bench, or `make bench`.
find_package(benchmark REQUIRED)
add_executable(airsusp_bench simulation_bench.cpp)
target_link_libraries(airsusp_bench PRIVATE airsusp::core benchmark::benchmark airsusp_warnings)
