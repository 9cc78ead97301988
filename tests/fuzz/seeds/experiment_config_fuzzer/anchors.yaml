# anchors, aliases and a misspelt key
box: &b {min: [-1, -1, -1], max: [1, 1, 1]}
structure:
  parts:
    - {procedural: cubes, region: *b}
  spacng: 0.5
