# Interwoven tubes, a stand-in for the paper's "tubes" structure (Englot &
# Hover 2010, Table I: 1280 nodes, 2562 triangles; the mesh is not public):
# four closed tubes woven over and under each other without touching.
# 8 segments around and 40 along each tube give 4 * 8 * 40 = 1280 vertices
# (the structure nodes at spacing 0) on 4 * 2 * 8 * 40 = 2560 triangles.
seed: 1

structure:
  spacing: 0            # m; 0 = the mesh vertices
  parts:
    - name: tubes
      procedural: tubes
      tubes: 4
      size: 10          # m, the centre lines fit in a disc of this diameter
      tube_radius: 0.5  # m
      around: 8
      along: 40
      waves: 2          # over-under waves per loop

vehicle:
  radius: 1.0

sonar:
  field_of_view_deg: 30
  min_range: 1
  max_range: 10
