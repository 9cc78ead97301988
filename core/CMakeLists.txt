# coverwalk::core — geometry, meshes, structure, scene, vehicle and sonar model.
add_library(coverwalk_core
  buried_nodes.cc
  collision_checker.cc
  coverage_graph.cc
  cspace_sampler.cc
  inspection_problem.cc
  interrupt.cc
  memory_budget.cc
  mesh_cleaning.cc
  mesh_loader.cc
  mesh_topology.cc
  motion_validator.cc
  node_index.cc
  procedural_structures.cc
  ray_caster.cc
  roadmap_builder.cc
  scene.cc
  sonar_model.cc
  structure.cc
  swept_fan.cc
  triangle_mesh.cc
  vehicle_model.cc
  view_search.cc
  winding_number.cc
)
add_library(coverwalk::core ALIAS coverwalk_core)
target_include_directories(coverwalk_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(coverwalk_core
  PUBLIC Eigen3::Eigen
  PRIVATE embree fcl assimp::assimp Ceres::ceres Threads::Threads coverwalk_warnings)
