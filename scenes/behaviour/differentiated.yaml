# behaviour/differentiated: the paper's Fig. 5 setting
# (scenes/paper/fig5-learn.yaml) where an agent that stayed 100 steps in
# one structure differentiates: it diffuses ten times less and produces
# twice the signal, and keeps its type when it leaves (README.md).
name: differentiated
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
  particle_color: type
output:
  dump_every: 50
figure:
  steps: [60, 150, 300]
differentiation:
  enabled: true
  after: 100
  diffusivity: 1e-3
  sensitivity: 0.1
  production: 0.6
