# Paper Fig. 2: diffusion only. 1403 agents of mass 2e-4 in two discs,
# Da = 1e-3, chi = 0, snapshots at 0, 200 and 1000 steps.
# The discs' positions are not given in the paper; two equal discs side by side.
# Check the spread law with: python3 scenes/paper/analyze.py spread OUT_DIR
name: fig2-diffusion
agents:
  count: 1403
  mass: 2e-4
  diffusivity: 1e-3
  sensitivity: 0
  init: disks
  disks: [[-0.2, 0.0, 0.15], [0.2, 0.0, 0.15]]
signal:
  patches: 100
  scheme: netlogo
  production: 0          # no signal is needed without chemotaxis
time:
  dt: 1e-3
  steps: 1000
render:
  every: 10
  layers: [density, particles, overlays]
  particle_color: single
  particle_radius: 0.003
output:
  dump_every: 100
figure:
  steps: [0, 200, 1000]
