# The study's sweep: each preference at strength 0.5 against none, on
# three seeds the scenes were not tuned on (README.md). Frames off: the
# measures come from each run's joins.csv (analyze.py).
scene: none.yaml
set:
  render.enabled: false
  video.enabled: false
  figure.steps: ""
  output.dump_every: 0
vary:
  behaviour.prefer: [none, closer, younger, smaller, less_dense]
seeds: [11, 12, 13]
