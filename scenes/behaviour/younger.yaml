# behaviour/younger: the paper's Fig. 5 setting (scenes/paper/fig5-learn.yaml:
# Fig. 3 d-f emergence, detection learning after 40 steps, similarity
# against the zone maximum, similar pairs only), where free agents head for the youngest structure they perceive ("fashion-paths").
# Speed 0.5 domain units per unit time, perception radius 0.2
# (README.md).
name: younger
agents:
  count: 2500
  mass: 4e-4
  diffusivity: 1e-2
  sensitivity: 0.1
  h_min: 0.12
  diffusion_kernel: spiky
signal:
  patches: 100
  scheme: netlogo
  deposit: patch
detection:
  enabled: true
  learning: true
  learn_after: 40
  lambda: 1
  rho: 0.3
  rho_prime: 0.1
  similarity: zone   # S_ij over each agent's zone maximum M_i (docs/MODEL.md 6)
  pairs: similar     # only pairs of similar density count and link
time:
  dt: 1e-3
  steps: 300
render:
  every: 10
  scale: log
  layers: [signal, links, particles, overlays]
  particle_color: structure
output:
  dump_every: 50
figure:
  steps: [60, 150, 300]
behaviour:
  prefer: younger
  strength: 0.5
  perception: 0.2
