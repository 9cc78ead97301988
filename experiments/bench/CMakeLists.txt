# Google Benchmark targets for the kernels. Run them by hand (see BENCHMARKS.md);
# they are not part of the test suite.
find_package(benchmark REQUIRED)
add_executable(bench_observe_arc bench_observe_arc.cc)
target_link_libraries(bench_observe_arc PRIVATE coverwalk::core benchmark::benchmark coverwalk_warnings)
target_compile_definitions(bench_observe_arc PRIVATE
  COVERWALK_SHARED_DIR="${COVERWALK_SHARED_DIR}")

# Whole-solve benchmark of the postman solvers against CBC (not Google
# Benchmark: one run per graph is seconds to minutes).
add_executable(bench_postman bench_postman.cc)
target_link_libraries(bench_postman PRIVATE coverwalk::experiments coverwalk_warnings)

# Random coverage instances (solvers/instance_generators.h) written as
# coverwalk-instance files, for bench_cuts.sh.
add_executable(generate_instance generate_instance.cc)
target_link_libraries(generate_instance PRIVATE coverwalk::solvers CLI11::CLI11 coverwalk_warnings)

# The buried-node classification checked against the planner on configs and
# meshes (core/buried_nodes.h; issue 11 item 6).
add_executable(check_buried check_buried.cc)
target_link_libraries(check_buried PRIVATE coverwalk::experiments CLI11::CLI11 coverwalk_warnings)
