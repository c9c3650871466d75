# Paper Fig. 3 1, 2, 3: emergence, Da = 1e-1, h_min = 0, snapshots at 100,
# 500, 1000 steps. netlogo scheme on 100 x 100 patches (see README.md for the
# evidence: pde never aggregates, 33 and 50 patches are chaotic).
# With h_min = 0 the Courant number exceeds 1 within ~5 steps (the median over
# the run is ~40): the default guard (stop) would end the run at step 5, and
# clamp lets agents collapse onto single points until h = 0 (step ~40). The
# paper ran plain explicit Euler, so this scene only warns.
name: fig3-123
agents:
  count: 2500
  mass: 4e-4
  diffusivity: 1e-1
  sensitivity: 0.1
  h_min: 0
signal:
  patches: 100
  scheme: netlogo
  diffusivity: 0.2
  production: 0.3
  evaporation: 0.1
time:
  dt: 1e-3
  steps: 1000
  cfl_action: warn
render:
  every: 10
  scale: log
  layers: [signal, particles, overlays]
  particle_color: single
output:
  dump_every: 100
figure:
  steps: [100, 500, 1000]
