#set planner.k=5
#set structure.parts[1].scale=2
#set solver.lp=ipopt
#set sonar={max_range: 12}
seed: 7
structure:
  spacing: 0.25
  parts:
    - name: hull
      role: obstacle
      mesh: ../meshes/hull.stl
      scale: 0.001
      translate: [1, 2, 3]
      rotate_deg: [0, 0, 90]
      crop: {min: [-10, -10, -10], max: [10, 10, 0]}
      submeshes: [a, "b c"]
      weld_tolerance: 1e-4
      min_triangle_area: 1e-9
      cancel_opposite_pairs: yes
    - procedural: sphere
      radius: 2
      segments: 8
      rings: 4
      center: [0, 0, 5]
    - procedural: cubes
      count: 2
      edge: 0.5
      region: {min: [-3, -3, -3], max: [3, 3, 3]}
      min_gap: 0.5
      seed: 4
      max_tries: 100
    - procedural: tubes
      tubes: 3
      size: 6
      tube_radius: 0.3
      around: 6
      along: 16
      waves: 1
vehicle: {radius: 0.5}
sonar:
  field_of_view_deg: 20
  min_range: 0.5
  max_range: 8
  beam_thickness: 0.1
  thickness_samples: 4
  limit_incidence: true
  max_incidence_deg: 60
cspace:
  min: [-20, -20, -20]
  max: [20, 20, 20]
  min_pitch_deg: -80
  max_pitch_deg: 30
start: {position: [0, 0, 15], pitch_deg: -45}
planner:
  k: 8
  missing_view_fraction: 0.1
  pitch_weight: 2
  max_samples: 1000
  stall_samples: 100
  require_new_coverage: false
  connector_distance: 3
  view_tries: 10
  view_edge_length: 0.5
  time_limit: 30
  max_batch: 8
  vertical_yaw_deg: 45
  view_search:
    preferred_range: 4
    view_from_front: false
    max_front_angle_deg: 60
    front_weight: 0.5
    max_iterations: 20
solver:
  lp: clp
  time_limit: 10
  relative_gap: 0.01
  node_limit: 100
  presolve_rows: false
  use_approximate_incumbent: false
  max_cut_rounds_root: 5
  max_cut_rounds_node: 2
  strong_branching_candidates: 0
  restricted_search_runs: 3
  restricted_search_time_fraction: 0.5
  usage_cuts: false
  group_cutset_cuts: false
  row_flow_cuts: true
  back_cuts: true
  parity_cuts: false
  cgl_cuts: false
  ip1_cuts: true
  ip1_stage_fraction: 0.2
  ip1_stage_node_limit: 50
  log: on
