# golden: the paths layer (render.layers: paths) -- two discs of 150
# agents each (radii 0.07 and 0.08, wider than structures.yaml's, so the
# agents travel to their structures), detection with the Fig. 5 reading
# from step 11 on. The frame of step 30 draws the trails of steps 1-30 of
# every agent that joined since step 1 (nearly all, at steps 11-19), in
# the colours of the structures joined, over the structures' areas and
# under the particles; that of step 60 draws none (no join in 31-60).
name: paths
agents:
  count: 300
  mass: 4e-4
  diffusivity: 1e-2
  sensitivity: 0.1
  h_min: 0.06
  diffusion_kernel: spiky
  init: disks
  disks: [[-0.1, 0.0, 0.07], [0.1, 0.05, 0.08]]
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
  steps: 60
  seed: 3
render:
  width: 320
  height: 320
  every: 30
  view: [0.0, 0.02, 0.2]
  layers: [signal, structures, paths, particles, overlays]
  paths_length: 30
  scale: log
  range: [0.01, 10]
  particle_radius: 0.002
video:
  enabled: false
figure:
  plots: false
