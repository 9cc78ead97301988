# The paper's sphere (Englot & Hover 2010, Table I): a UV sphere of radius 5 m
# with 24 segments and 20 latitude rings plus the two poles, generated here
# (the paper's mesh is not public).
#
# Structure nodes: at spacing 0 (the mesh vertices, as in the paper) there are
# 24 * 20 + 2 = 482 nodes on 2 * 24 * 20 = 960 triangles, the counts of
# Table I. A positive spacing (e.g. 0.5 m, the default) places denser nodes
# on the triangles instead:
#   coverwalk mesh-info configs/sphere.yaml --spacing 0.5
seed: 1

structure:
  spacing: 0            # m; 0 = the mesh vertices -> 482 nodes
  parts:
    - name: sphere
      role: inspect
      procedural: sphere
      radius: 5         # m
      segments: 24
      rings: 20
      center: [0, 0, 0]

# The paper's vehicle and sonar (a HAUV with a DIDSON-like profiling sonar).
vehicle:
  radius: 1.0           # m, bounding sphere of the hull with margin

sonar:
  field_of_view_deg: 30
  min_range: 1          # m
  max_range: 10         # m

# cspace: not given -> the scene's box grown by sonar.max_range.
# start:  not given -> chosen by the planner.
