# The study's sweep on six more seeds (21-26), which nothing here was
# chosen on: each preference at strength 0.5 against none, the scenes as
# they are (perception 0.2). README.md's "Against the issue's bar".
scene: none.yaml
set:
  render.enabled: false
  video.enabled: false
  figure.steps: ""
  output.dump_every: 0
vary:
  behaviour.prefer: [none, closer, younger, smaller, less_dense]
seeds: [21, 22, 23, 24, 25, 26]
