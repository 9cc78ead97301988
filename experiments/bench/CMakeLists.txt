# Google Benchmark targets for the kernels. Run them by hand (see BENCHMARKS.md);
# they are not part of the test suite.
find_package(benchmark REQUIRED)
add_executable(bench_observe_arc bench_observe_arc.cc)
target_link_libraries(bench_observe_arc PRIVATE coverwalk::core benchmark::benchmark coverwalk_warnings)
target_compile_definitions(bench_observe_arc PRIVATE
  COVERWALK_SHARED_DIR="${COVERWALK_SHARED_DIR}")
