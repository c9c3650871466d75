# golden: density heatmap on a log scale (magma), reflecting walls, links,
# particles coloured by state, overlays; plus the montage (figure.png) of
# three steps. 256x256, 400 agents, 60 steps.
domain:
  boundary: reflect
agents:
  count: 400
  h_min: 0.01
  init: disks
  disks: [[-0.2, 0.1, 0.2], [0.25, -0.2, 0.15]]
signal:
  patches: 32
detection:
  enabled: true
  learn_after: 10
time:
  steps: 60
  seed: 11
  cfl_action: clamp
render:
  width: 256
  height: 256
  every: 20
  layers: [density, links, particles, overlays]
  colormap: magma
  scale: log
  particle_color: state
video:
  enabled: false
figure:
  steps: [0, 30, 60]
  plots: false
