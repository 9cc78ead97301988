# A propeller-class structure (the paper's propeller, Table I: 1922 nodes on
# 712 triangles): the 4-blade BladeX propeller from shared/meshes, cropped
# from its shaft and scaled from its 250 mm model to a 5 m ship propeller.
# The file is in millimetres; 20 mm per mm = 0.02 m per file unit.
seed: 1

structure:
  spacing: 0.5                 # m, the paper's node spacing
  parts:
    - name: propeller
      role: inspect
      mesh: ../../shared/meshes/propeller_4blade_shaft_bladex.stl
      scale: 0.02              # file mm -> m, scaled x20
      # keep the hub and blades (x > -100 mm in the file = -2 m here). The
      # cut leaves a shaft stub open at its end: every run warns "open
      # mesh: 22 boundary edges", the ring of the cut, and that is expected.
      crop: {min: [-2, -100, -100], max: [100, 100, 100]}
      # 20 triangles are reversed copies of others, zero-thickness flaps at
      # the blade roots: cancelling both members of each pair (40 triangles)
      # leaves the whole file's mesh closed and manifold; keeping one of
      # each would add 25 boundary and 5 non-manifold edges. (The cut above
      # then opens it at the shaft only.)
      cancel_opposite_pairs: true

vehicle:
  radius: 1.0

sonar:
  field_of_view_deg: 30
  min_range: 1
  max_range: 10

planner:
  k: 10
  missing_view_fraction: 0.05
