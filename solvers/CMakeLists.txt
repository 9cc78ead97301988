# coverwalk::solvers — LP backends, branch-and-cut, postman models, walks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
pkg_check_modules(CGL REQUIRED IMPORTED_TARGET cgl osi-clp)

add_library(coverwalk_solvers
  clp_lp_backend.cc
  coverage_instance.cc
  instance_generators.cc
  ipopt_lp_backend.cc
  lp_backend.cc
  lp_model.cc
  postman_heuristics.cc
  postman_model.cc
  postman_presolve.cc
  cbc_reference.cc
  shortest_paths.cc
  walk.cc
  branch_and_cut.cc
  node_queue.cc
  cut_pool.cc
  branching.cc
  reduced_cost_fixing.cc
  connectivity_separator.cc
  cut_separator.cc
  cgl_separator.cc
  gomory_hu_tree.cc
  parity_separator.cc
  postman_mip.cc
  postman_solver.cc
  restricted_search.cc
)
add_library(coverwalk::solvers ALIAS coverwalk_solvers)
# The generators promise the same instance from a seed on every platform: no
# fused multiply-adds (clang contracts by default, and so does GCC with
# -std=gnu++).
set_source_files_properties(instance_generators.cc PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off")
target_include_directories(coverwalk_solvers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(coverwalk_solvers
  PUBLIC coverwalk::core
  PRIVATE PkgConfig::IPOPT PkgConfig::CLP PkgConfig::CBC PkgConfig::CGL
          coverwalk_warnings)
