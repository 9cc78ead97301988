# A ship-class structure (the paper's ship, Table I: the running gear of a
# ship inspected, the hull around it an obstacle): the stern block of an
# offshore vessel from vesseljs (MIT), with its two ducted propulsors on
# struts, fins and skeg. The running gear below z = 10 m is inspected; the
# whole block, hull included, blocks sight lines and the vehicle.
seed: 1

structure:
  spacing: 0.5                 # m, the paper's node spacing
  parts:
    - name: running_gear
      role: inspect
      mesh: ../tests/data/stern_section_twin_nozzle_vesseljs.stl
      crop: {min: [-163, -21, -1], max: [-148, 21, 10]}
    - name: hull
      role: obstacle
      mesh: ../tests/data/stern_section_twin_nozzle_vesseljs.stl

vehicle:
  radius: 1.0

sonar:
  field_of_view_deg: 30
  min_range: 1
  max_range: 10

planner:
  k: 10
  missing_view_fraction: 0.05
