# Benchmarks print figures; they assert nothing (they are not tests).
add_executable(bench_world bench_world.cc)
target_link_libraries(bench_world PRIVATE bioforage_world)
add_executable(bench_agent bench_agent.cc)
target_link_libraries(bench_agent PRIVATE bioforage_agent)
# Google Benchmark micro-benchmarks of the hot functions (Debian libbenchmark-dev).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_micro bench_micro.cc)
  target_link_libraries(bench_micro PRIVATE bioforage_world bioforage_agent benchmark::benchmark)
  target_compile_options(bench_micro PRIVATE ${BIOFORAGE_WARNINGS})
else()
  message(STATUS "Google Benchmark not found: bench_micro is not built (apt-get install libbenchmark-dev)")
endif()
