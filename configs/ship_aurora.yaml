# A real mesh: the collision mesh of the 37 m "Aurora" surface vessel
# (uuvsimulator/uuv_simulator, Apache-2.0; see /work/shared/meshes/SOURCES.md):
# hull with bulb bow, twin-skeg stern, superstructure and mast; 82 parts, open,
# with degenerate and duplicate triangles (cleaned on load). Long axis y, z up,
# keel at z = -2.29 m, waterline taken at z = 0.
#
# The underwater hull (z <= 0) is inspected; the whole ship is an obstacle for
# rays and the vehicle, and the vehicle stays below the surface (cspace z <= -1,
# one vehicle radius under the water).
seed: 1

structure:
  spacing: 0.5                 # m, the paper's node spacing
  parts:
    - name: underwater_hull
      role: inspect
      mesh: ../../shared/meshes/ship_aurora_37m_uuvsim.stl
      crop: {min: [-20, -30, -10], max: [20, 30, 0]}
    - name: ship
      role: obstacle
      mesh: ../../shared/meshes/ship_aurora_37m_uuvsim.stl

cspace:
  min: [-18, -29, -13]         # the hull's box grown by the 10 m max range
  max: [15, 29, -1]            # one vehicle radius below the surface
  min_pitch_deg: -90
  max_pitch_deg: 90

vehicle:
  radius: 1.0

sonar:
  field_of_view_deg: 30
  min_range: 1
  max_range: 10

planner:
  k: 10
  missing_view_fraction: 0.05
