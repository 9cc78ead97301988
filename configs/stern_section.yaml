# A real mesh: the low-poly stern block of an offshore vessel with two ducted
# propulsors on struts, fins and skeg (shiplab/vesseljs, MIT licence; see
# /work/shared/meshes/SOURCES.md). The file is in metres: a 40 x 40 x 30 m
# block, closed, 2939 vertices and 5882 triangles once STL corners are welded.
seed: 1

structure:
  # m, the paper's node spacing: 83,239 nodes on this 11,530 m^2 block
  # (0 = the 2939 vertices).
  spacing: 0.5
  parts:
    - name: stern
      role: inspect
      # relative to this file's folder
      mesh: ../tests/data/stern_section_twin_nozzle_vesseljs.stl
      scale: 1          # file units are metres
      translate: [0, 0, 0]
      rotate_deg: [0, 0, 0]

vehicle:
  radius: 1.0

sonar:
  field_of_view_deg: 30
  min_range: 1
  max_range: 10
