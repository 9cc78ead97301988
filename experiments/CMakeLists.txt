# coverwalk::experiments — configs, the command line, runners and reports.
add_library(coverwalk_experiments
  build_graph_command.cc
  config_reader.cc
  experiment_config.cc
  scene_builder.cc
  mesh_info_command.cc
  plan_command.cc
  plot_command.cc
  result_exports.cc
  result_files.cc
  result_folder.cc
  solve_command.cc
  verify_command.cc
  walk_csv.cc
  walk_verifier.cc
  plan_summary.cc table_command.cc sweep_command.cc
)
add_library(coverwalk::experiments ALIAS coverwalk_experiments)
target_include_directories(coverwalk_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(coverwalk_experiments
  PUBLIC coverwalk::core coverwalk::solvers yaml-cpp CLI11::CLI11
  PRIVATE coverwalk_warnings)
# FindPlotScript() (plot_command.cc) locates experiments/scripts/ with it.
target_compile_definitions(coverwalk_experiments PRIVATE COVERWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(coverwalk coverwalk_main.cc)
target_link_libraries(coverwalk PRIVATE coverwalk::experiments coverwalk_warnings)
target_compile_definitions(coverwalk PRIVATE COVERWALK_VERSION="${PROJECT_VERSION}")

if(COVERWALK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
