# strength x preference x seeds: how the joined structures' distance, age,
# members and density move with the speed of the preference (README.md).
scene: none.yaml
set:
  render.enabled: false
  video.enabled: false
  figure.steps: ""
  output.dump_every: 0
vary:
  behaviour.prefer: [closer, younger, smaller, less_dense]
  behaviour.strength: [0, 0.25, 0.5, 1]
seeds: [11, 12, 13]
