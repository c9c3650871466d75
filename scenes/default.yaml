# A short aggregation run with structure detection: 2500 agents gather on the
# signal they produce (netlogo scheme, 100 x 100 patches, the paper's Fig. 3
# rates at Da = 1e-2), a minimum zone radius keeps the Courant number below
# the guard (max c ~0.6-0.9, see scenes/paper/README.md), and the Hopfield
# detection links agents into structures after 40 steps of learning.
name: default
agents:
  count: 2500
  mass: 4e-4
  diffusivity: 1e-2
  sensitivity: 0.1
  h_min: 0.09
signal:
  patches: 100
  scheme: netlogo
  diffusivity: 0.2
  production: 0.3
  evaporation: 0.1
detection:
  enabled: true
  learning: true
  learn_after: 40
time:
  dt: 1e-3
  steps: 300
  seed: 1
render:
  width: 512
  height: 512
  every: 3
  layers: [signal, links, particles, overlays]
  colormap: magma
  scale: log
  range: [0.01, 300]
  particle_radius: 0.004
  particle_color: structure
  link_colormap: greys
video:
  fps: 30
figure:
  steps: [0, 50, 100, 300]
