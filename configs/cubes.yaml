# Six randomly placed 1 m cubes (Englot & Hover 2010): each face has its four
# corners and its centre, 5 nodes and 4 triangles, so at spacing 0 (the mesh
# vertices) there are 6 * 14 = 84 structure nodes on 6 * 24 = 144 triangles.
# The placement is a function of a seed only: the part's own `seed:` when it
# gives one, else the run's (the `seed` below, which `--seed` replaces), as
# here, so every seed of a sweep plans on its own six cubes. Give the part a
# `seed: N` to keep one placement whatever the run's seed.
seed: 1

structure:
  spacing: 0            # m; 0 = the mesh vertices
  parts:
    - name: cubes
      procedural: cubes
      count: 6
      edge: 1           # m
      region: {min: [-5, -5, -5], max: [5, 5, 5]}   # m, cube centres
      min_gap: 1        # m between cube surfaces

vehicle:
  radius: 1.0

sonar:
  field_of_view_deg: 30
  min_range: 1
  max_range: 10
