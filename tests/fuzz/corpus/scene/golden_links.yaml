# golden: signal heatmap, detected-structure links, particles by structure,
# overlays with colorbar. Small and short: 256x256, 300 agents, 60 steps.
domain:
  half_width: 0.5
  boundary: periodic
agents:
  count: 300
  diffusivity: 0.001
  sensitivity: 0.1
  init: uniform
signal:
  patches: 40
detection:
  enabled: true
  learn_after: 10
time:
  dt: 0.001
  steps: 60
  seed: 7
render:
  width: 256
  height: 256
  every: 20
video:
  enabled: false
figure:
  plots: false
