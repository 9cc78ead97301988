# A real mesh: the aft body of the Duisburg Test Case post-Panamax container
# ship (OpenFOAM tutorials geometry, GPL-3.0-or-later; see
# /work/shared/meshes/SOURCES.md), at full scale: the file is the 1:59.407
# model in metres, so scale 59.407 gives a 66 x 51 x 34 m stern section with
# skeg and shaft boss (no propeller or rudder). Open at its forward cut.
# Keel at z = 0; the design draught of the DTC is 14.5 m.
#
# The hull below the waterline is inspected; the whole section is an obstacle
# for rays and the vehicle, which stays below the surface.
seed: 1

structure:
  spacing: 1.0                 # m: 0.5 m gives ~90k nodes on this hull
  parts:
    - name: underwater_stern
      role: inspect
      mesh: ../../shared/meshes/dtc_hull_stern_section.stl
      scale: 59.407            # model scale 1:59.407 -> full scale
      crop: {min: [-100, -100, -100], max: [100, 100, 14.5]}
    - name: stern
      role: obstacle
      mesh: ../../shared/meshes/dtc_hull_stern_section.stl
      scale: 59.407

cspace:
  min: [-17, -36, -10]         # the hull's box grown by the 10 m max range
  max: [58, 36, 13.5]          # short of the open forward cut (x = 59.4:
                               # the vehicle must not enter the hull there);
                               # one vehicle radius below the waterline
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
