# A composite mesh for the buried-node benchmark (BENCHMARKS.md "Buried
# nodes"): two copies of the BladeX propeller with its whole shaft (closed
# meshes), never merged. The second is turned 45 degrees about the shaft axis
# and pushed 0.6 m forward, so that its blade roots sit inside the first
# copy's hub and the hubs and shafts overlap, as in CAD exports made of parts.
# Run: build/experiments/bench/check_buried experiments/bench/composite_propeller.yaml
seed: 1
structure:
  spacing: 0.25
  parts:
    - name: propeller_a
      mesh: ../../../shared/meshes/propeller_4blade_shaft_bladex.stl
      scale: 0.02
      cancel_opposite_pairs: true
    - name: propeller_b
      mesh: ../../../shared/meshes/propeller_4blade_shaft_bladex.stl
      scale: 0.02
      rotate_deg: [45, 0, 0]
      translate: [0.6, 0, 0]
      cancel_opposite_pairs: true
vehicle:
  radius: 1.0
sonar:
  field_of_view_deg: 30
  min_range: 1
  max_range: 10
