include(GoogleTest)

# Per test; the sanitizer presets raise it (their builds run several times
# slower), the tests themselves stay as they are.
set(COVERWALK_TEST_TIMEOUT 300 CACHE STRING "Seconds one test may take before CTest stops it")

# Suites that run code on several threads (ParallelFor, roadmap batches, the
# walk verifier's legs, Cgl jobs, sweep jobs): built by this target and
# labelled `parallel`, which is what the tsan preset builds and runs.
add_custom_target(coverwalk_parallel_tests)

# One executable per suite: suites build and fail independently.
# coverwalk_add_test(name [PARALLEL] sources...)
function(coverwalk_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "PARALLEL" "" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE coverwalk::experiments GTest::gtest_main coverwalk_warnings)
  target_compile_definitions(${name} PRIVATE
    COVERWALK_SHARED_DIR="${COVERWALK_SHARED_DIR}"
    COVERWALK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    COVERWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(properties TIMEOUT ${COVERWALK_TEST_TIMEOUT})
  if(arg_PARALLEL)
    list(APPEND properties LABELS parallel)
    add_dependencies(coverwalk_parallel_tests ${name})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

# core
coverwalk_add_test(geometry_test core/geometry_test.cc)
coverwalk_add_test(mesh_cleaning_test core/mesh_cleaning_test.cc)
coverwalk_add_test(mesh_loader_test core/mesh_loader_test.cc)
coverwalk_add_test(structure_test core/structure_test.cc)
coverwalk_add_test(procedural_structures_test core/procedural_structures_test.cc)
coverwalk_add_test(ray_caster_test PARALLEL core/ray_caster_test.cc)
coverwalk_add_test(collision_checker_test PARALLEL core/collision_checker_test.cc)
coverwalk_add_test(scene_test core/scene_test.cc)
coverwalk_add_test(node_index_test core/node_index_test.cc)
coverwalk_add_test(sonar_model_test core/sonar_model_test.cc)
coverwalk_add_test(swept_fan_test core/swept_fan_test.cc)
coverwalk_add_test(observe_arc_reference_test core/observe_arc_reference_test.cc)
coverwalk_add_test(coverage_graph_test core/coverage_graph_test.cc)
coverwalk_add_test(view_search_test PARALLEL core/view_search_test.cc)
coverwalk_add_test(roadmap_builder_test PARALLEL core/roadmap_builder_test.cc)
coverwalk_add_test(parallel_for_test PARALLEL core/parallel_for_test.cc)
coverwalk_add_test(interrupt_test core/interrupt_test.cc)
coverwalk_add_test(memory_budget_test core/memory_budget_test.cc)
coverwalk_add_test(buried_nodes_test PARALLEL core/buried_nodes_test.cc)

# solvers
coverwalk_add_test(lp_backend_test solvers/lp_backend_test.cc)
coverwalk_add_test(coverage_instance_test solvers/coverage_instance_test.cc)
coverwalk_add_test(instance_generators_test solvers/instance_generators_test.cc)
coverwalk_add_test(cbc_reference_test solvers/cbc_reference_test.cc)
coverwalk_add_test(walk_test solvers/walk_test.cc)
coverwalk_add_test(postman_model_test solvers/postman_model_test.cc)
coverwalk_add_test(postman_heuristics_test solvers/postman_heuristics_test.cc)
coverwalk_add_test(postman_presolve_test solvers/postman_presolve_test.cc)
coverwalk_add_test(postman_catalogue_test solvers/postman_catalogue_test.cc)
coverwalk_add_test(branch_and_cut_test solvers/branch_and_cut_test.cc)
coverwalk_add_test(node_queue_test solvers/node_queue_test.cc)
coverwalk_add_test(cut_pool_test solvers/cut_pool_test.cc)
coverwalk_add_test(branching_test PARALLEL solvers/branching_test.cc)
coverwalk_add_test(reduced_cost_fixing_test solvers/reduced_cost_fixing_test.cc)
coverwalk_add_test(connectivity_separator_test solvers/connectivity_separator_test.cc)
coverwalk_add_test(gomory_hu_tree_test solvers/gomory_hu_tree_test.cc)
coverwalk_add_test(parity_separator_test solvers/parity_separator_test.cc)
coverwalk_add_test(cgl_separator_test PARALLEL solvers/cgl_separator_test.cc)
coverwalk_add_test(postman_solver_test solvers/postman_solver_test.cc)
coverwalk_add_test(restricted_search_test PARALLEL solvers/restricted_search_test.cc)

# experiments
coverwalk_add_test(config_reader_test experiments/config_reader_test.cc)
coverwalk_add_test(experiment_config_test experiments/experiment_config_test.cc)
coverwalk_add_test(buried_check_test experiments/buried_check_test.cc)
coverwalk_add_test(cli_test experiments/cli_test.cc)
coverwalk_add_test(walk_verifier_test PARALLEL experiments/walk_verifier_test.cc)
if(TARGET walk_verifier_test)
  target_link_libraries(walk_verifier_test PRIVATE coverwalk_walk_world)
endif()
if(TARGET cli_test)
  target_compile_definitions(cli_test PRIVATE COVERWALK_BINARY="$<TARGET_FILE:coverwalk>")
  add_dependencies(cli_test coverwalk)
endif()
coverwalk_add_test(solve_cli_test experiments/solve_cli_test.cc)
if(TARGET solve_cli_test)
  target_compile_definitions(solve_cli_test PRIVATE COVERWALK_BINARY="$<TARGET_FILE:coverwalk>")
  add_dependencies(solve_cli_test coverwalk)
endif()
coverwalk_add_test(resource_bounds_cli_test experiments/resource_bounds_cli_test.cc)
if(TARGET resource_bounds_cli_test)
  target_compile_definitions(resource_bounds_cli_test PRIVATE COVERWALK_BINARY="$<TARGET_FILE:coverwalk>")
  add_dependencies(resource_bounds_cli_test coverwalk)
endif()
coverwalk_add_test(solve_options_cli_test experiments/solve_options_cli_test.cc)
if(TARGET solve_options_cli_test)
  target_compile_definitions(solve_options_cli_test PRIVATE COVERWALK_BINARY="$<TARGET_FILE:coverwalk>")
  add_dependencies(solve_options_cli_test coverwalk)
endif()
coverwalk_add_test(plan_cli_test experiments/plan_cli_test.cc)
if(TARGET plan_cli_test)
  target_compile_definitions(plan_cli_test PRIVATE COVERWALK_BINARY="$<TARGET_FILE:coverwalk>")
  add_dependencies(plan_cli_test coverwalk)
endif()
coverwalk_add_test(plot_test experiments/plot_test.cc)
if(TARGET plot_test)
  target_compile_definitions(plot_test PRIVATE COVERWALK_BINARY="$<TARGET_FILE:coverwalk>")
  add_dependencies(plot_test coverwalk)
endif()
coverwalk_add_test(viewer_page_test experiments/viewer_page_test.cc)
coverwalk_add_test(json_files_test experiments/json_files_test.cc)
coverwalk_add_test(json_reference_test experiments/json_reference_test.cc)
if(TARGET json_reference_test)
  target_compile_definitions(json_reference_test PRIVATE COVERWALK_BINARY="$<TARGET_FILE:coverwalk>")
  add_dependencies(json_reference_test coverwalk)
endif()
coverwalk_add_test(table_sweep_test PARALLEL experiments/table_sweep_test.cc)
if(TARGET table_sweep_test)
  target_compile_definitions(table_sweep_test PRIVATE COVERWALK_BINARY="$<TARGET_FILE:coverwalk>")
  add_dependencies(table_sweep_test coverwalk)
endif()
# Runs `cmake --install` of this build into temporary prefixes: needs the
# installed targets built first.
coverwalk_add_test(install_test experiments/install_test.cc)
if(TARGET install_test)
  target_compile_definitions(install_test PRIVATE
    COVERWALK_BINARY="$<TARGET_FILE:coverwalk>"
    COVERWALK_CMAKE_COMMAND="${CMAKE_COMMAND}"
    COVERWALK_BUILD_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(install_test coverwalk)
endif()

# pytest suites: one CTest test `<prefix>.<stem>` per test_*.py file of the
# calling folder, so that they run side by side under `ctest -j`, with the
# interpreter the module was built for, the build tree's package on
# PYTHONPATH, and the CLI, the source folder, cmake and the build folder
# named in the environment.
# coverwalk_add_pytest_files(prefix LABELS label... [SKIP_RETURN_CODE code])
function(coverwalk_add_pytest_files prefix)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "SKIP_RETURN_CODE" "LABELS")
  file(GLOB files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
  foreach(file ${files})
    get_filename_component(stem "${file}" NAME_WE)
    add_test(NAME ${prefix}.${stem}
      COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${file}"
      WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
    set_tests_properties(${prefix}.${stem} PROPERTIES
      LABELS "${arg_LABELS}"
      TIMEOUT ${COVERWALK_TEST_TIMEOUT}
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;COVERWALK_BINARY=$<TARGET_FILE:coverwalk>;COVERWALK_SOURCE_DIR=${PROJECT_SOURCE_DIR};COVERWALK_CMAKE_COMMAND=${CMAKE_COMMAND};COVERWALK_BUILD_DIR=${PROJECT_BINARY_DIR}")
    if(DEFINED arg_SKIP_RETURN_CODE)
      set_tests_properties(${prefix}.${stem} PROPERTIES
        SKIP_RETURN_CODE ${arg_SKIP_RETURN_CODE})
    endif()
  endforeach()
endfunction()

# The Python module's pytest suite (experiments/python/).
if(COVERWALK_BUILD_PYTHON)
  add_subdirectory(python)
  # The 3D viewer in a real browser (needs the package for graph data).
  add_subdirectory(viewer)
endif()

# The libFuzzer harnesses' sources, built here as replay tests of
# tests/data/regressions/ and their seeds (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# sanitizers: the suppression files' rules, and for each entry a test that
# shows the report in the dependency alone (each probe links one dependency,
# not coverwalk). PARALLEL: the tsan preset runs it too.
add_executable(assimp_stl_leak_probe sanitizers/assimp_stl_leak_probe.cc)
target_link_libraries(assimp_stl_leak_probe PRIVATE assimp::assimp coverwalk_warnings)
add_executable(embree_commit_race_probe sanitizers/embree_commit_race_probe.cc)
target_link_libraries(embree_commit_race_probe PRIVATE embree coverwalk_warnings)
coverwalk_add_test(sanitizer_suppressions_test PARALLEL sanitizers/sanitizer_suppressions_test.cc)
if(TARGET sanitizer_suppressions_test)
  target_compile_definitions(sanitizer_suppressions_test PRIVATE
    ASSIMP_STL_LEAK_PROBE="$<TARGET_FILE:assimp_stl_leak_probe>"
    EMBREE_COMMIT_RACE_PROBE="$<TARGET_FILE:embree_commit_race_probe>")
  add_dependencies(sanitizer_suppressions_test assimp_stl_leak_probe embree_commit_race_probe)
endif()
add_subdirectory(slurm)
