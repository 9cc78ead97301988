# One harness per input format, `<reader>_fuzzer.cc` (fuzz_support.h says
# what a harness does and what counts as a finding):
#   coverage_instance_fuzzer   plain-text coverage instances (solve)
#   coverage_graph_fuzzer      .cwg graphs (verify --graph, solve)
#   experiment_config_fuzzer   YAML configs and --set overrides
#   walk_csv_fuzzer            walk CSVs (verify --walk)
#   mesh_{stl,obj,ply,off}_fuzzer  mesh files (mesh_fuzzer.cc, one per
#                              extension)
# With COVERWALK_FUZZ=ON (preset fuzz) each is a libFuzzer executable
# (experiments/bench/fuzz.sh runs them) and the target fuzz_seeds gathers
# their seed corpora into build-fuzz/fuzz/seeds/<harness>/. Otherwise each is
# <harness>_replay, a CTest test (FuzzReplay.<harness>) that runs the harness
# once on every file of tests/data/regressions/<harness>/ (inputs the fuzzer
# found that once failed) and tests/fuzz/seeds/<harness>/, plus the fixtures
# named below.

# The sphere problem of the walk verifier's tests (tests/walk_world.h),
# defined here because the fuzz preset builds only this folder.
add_library(coverwalk_walk_world STATIC ${PROJECT_SOURCE_DIR}/tests/walk_world.cc)
target_link_libraries(coverwalk_walk_world
  PUBLIC coverwalk::core
  PRIVATE coverwalk_warnings)

add_library(coverwalk_fuzz_support STATIC fuzz_support.cc)
target_link_libraries(coverwalk_fuzz_support
  PUBLIC coverwalk::experiments coverwalk_walk_world
  PRIVATE coverwalk_warnings)

set(COVERWALK_FUZZ_REGRESSIONS "${PROJECT_SOURCE_DIR}/tests/data/regressions")
set(COVERWALK_FUZZ_SEEDS "${CMAKE_CURRENT_SOURCE_DIR}/seeds")

# coverwalk_add_fuzzer(name source [DEFINITIONS d...] [REPLAY file-or-dir...])
function(coverwalk_add_fuzzer name source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "DEFINITIONS;REPLAY")
  if(COVERWALK_FUZZ)
    set(target ${name})
  else()
    set(target ${name}_replay)
  endif()
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE coverwalk_fuzz_support coverwalk_warnings)
  target_compile_definitions(${target} PRIVATE ${arg_DEFINITIONS})
  if(COVERWALK_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE replay_main.cc)
    add_test(NAME FuzzReplay.${name}
             COMMAND ${target} ${COVERWALK_FUZZ_REGRESSIONS}/${name}
                     ${COVERWALK_FUZZ_SEEDS}/${name} ${arg_REPLAY})
    set_tests_properties(FuzzReplay.${name} PROPERTIES TIMEOUT 300)
  endif()
endfunction()

set(data "${PROJECT_SOURCE_DIR}/tests/data")
coverwalk_add_fuzzer(coverage_instance_fuzzer coverage_instance_fuzzer.cc)
coverwalk_add_fuzzer(coverage_graph_fuzzer coverage_graph_fuzzer.cc)
coverwalk_add_fuzzer(experiment_config_fuzzer experiment_config_fuzzer.cc
  REPLAY ${PROJECT_SOURCE_DIR}/configs)
coverwalk_add_fuzzer(walk_csv_fuzzer walk_csv_fuzzer.cc)
coverwalk_add_fuzzer(plan_summary_fuzzer plan_summary_fuzzer.cc
  REPLAY ${data}/json_reference)
coverwalk_add_fuzzer(mesh_stl_fuzzer mesh_fuzzer.cc
  DEFINITIONS COVERWALK_FUZZ_MESH_EXTENSION=".stl"
  REPLAY ${data}/cube_ascii.stl ${data}/dirty_cube_ascii.stl ${data}/empty.stl
         ${data}/garbage.stl)
coverwalk_add_fuzzer(mesh_obj_fuzzer mesh_fuzzer.cc
  DEFINITIONS COVERWALK_FUZZ_MESH_EXTENSION=".obj"
  REPLAY ${data}/cube_and_plate.obj)
coverwalk_add_fuzzer(mesh_ply_fuzzer mesh_fuzzer.cc
  DEFINITIONS COVERWALK_FUZZ_MESH_EXTENSION=".ply"
  REPLAY ${data}/cube.ply)
coverwalk_add_fuzzer(mesh_off_fuzzer mesh_fuzzer.cc
  DEFINITIONS COVERWALK_FUZZ_MESH_EXTENSION=".off"
  REPLAY ${data}/cube.off)

if(COVERWALK_FUZZ)
  add_executable(fuzz_seed_writer fuzz_seed_writer.cc)
  target_link_libraries(fuzz_seed_writer PRIVATE coverwalk_fuzz_support coverwalk_warnings)
  # Rebuilt on every build (cheap); fuzz.sh reads them from here.
  add_custom_target(fuzz_seeds ALL
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gather_seeds.sh
            ${PROJECT_BINARY_DIR}/fuzz/seeds $<TARGET_FILE:fuzz_seed_writer>
            ${COVERWALK_SHARED_DIR}
    DEPENDS fuzz_seed_writer
    COMMENT "Gathering the fuzz seed corpora into ${PROJECT_BINARY_DIR}/fuzz/seeds"
    VERBATIM)
endif()
