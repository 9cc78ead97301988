# coverwalk::experiments — configs, the command line, runners and reports.
add_library(coverwalk_experiments
  build_graph_command.cc
  buried_check.cc
  config_reader.cc
  experiment_config.cc
  json_files.cc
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
  view_command.cc
  viewer_page.cc
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc
)
# The viewer's page and script (experiments/viewer/), embedded in the binary.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc
  COMMAND ${CMAKE_COMMAND}
          -DHTML=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc
          -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer/embed_viewer.cmake
  DEPENDS viewer/viewer.html viewer/viewer.js viewer/embed_viewer.cmake
  COMMENT "Embedding the viewer's page and script")
add_library(coverwalk::experiments ALIAS coverwalk_experiments)
target_include_directories(coverwalk_experiments PUBLIC ${PROJECT_SOURCE_DIR})
# nlohmann_json is PUBLIC: json_files.h, a public header, is written in its
# types.
target_link_libraries(coverwalk_experiments
  PUBLIC coverwalk::core coverwalk::solvers yaml-cpp CLI11::CLI11
         nlohmann_json::nlohmann_json
  PRIVATE coverwalk_warnings)
# FindPlotScript() (plot_command.cc) looks for the installed plot script
# relative to the running binary (share/coverwalk from bin/, whatever prefix
# `cmake --install --prefix` chose), then in the source tree's
# experiments/scripts/.
set(COVERWALK_INSTALL_SHARE_DIR "${CMAKE_INSTALL_DATADIR}/coverwalk")
file(RELATIVE_PATH COVERWALK_SHARE_FROM_BIN
  "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_PREFIX}/${COVERWALK_INSTALL_SHARE_DIR}")
target_compile_definitions(coverwalk_experiments PRIVATE
  COVERWALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COVERWALK_SHARE_FROM_BIN="${COVERWALK_SHARE_FROM_BIN}")

add_executable(coverwalk coverwalk_main.cc)
target_link_libraries(coverwalk PRIVATE coverwalk::experiments coverwalk_warnings)
target_compile_definitions(coverwalk PRIVATE COVERWALK_VERSION="${PROJECT_VERSION}")

# What `coverwalk` needs at run time: itself and the plot script (plot, and
# plan's figures).
install(TARGETS coverwalk RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS scripts/plot_results.py DESTINATION ${COVERWALK_INSTALL_SHARE_DIR})

if(COVERWALK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(COVERWALK_BUILD_PYTHON)
  add_subdirectory(python)
endif()
