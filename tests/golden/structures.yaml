# golden: the structures layer (render.layers: structures) -- two discs of
# 150 agents each, detection with the Fig. 5 reading, drawn as filled areas
# shaded by their mean link weight under the links and the particles, whose
# members are drawn without a rim (particle radius ~3.6 px).
name: structures
agents:
  count: 300
  mass: 4e-4
  diffusivity: 1e-2
  sensitivity: 0.1
  h_min: 0.06
  diffusion_kernel: spiky
  init: disks
  disks: [[-0.1, 0.0, 0.03], [0.1, 0.05, 0.04]]
signal:
  patches: 100
  scheme: netlogo
  deposit: patch
detection:
  enabled: true
  learn_after: 10
  similarity: zone
  pairs: similar
time:
  steps: 40
  seed: 3
render:
  width: 320
  height: 320
  every: 20
  view: [0.0, 0.02, 0.14]
  layers: [signal, structures, links, particles, overlays]
  scale: log
  range: [0.01, 10]
  particle_radius: 0.003
video:
  enabled: false
figure:
  plots: false
