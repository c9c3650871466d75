# Paper Fig. 3 d, e, f: emergence with a minimum zone radius, Da = 1e-2,
# snapshots at 50, 100, 300 steps. The paper's h_min = 6e-2 is read as an SPH
# smoothing length (support 2h), i.e. a support radius of 0.12 here; the
# literal reading (support 0.06) changes little. Evidence in README.md.
# Signal: each patch holding agents gains alpha max u_i once a step
# (signal.deposit: patch), and the spiky kernel drives the diffusion: the
# groups are flat discs with a sharp edge, as in the paper; the literal
# reading is fig3-def-agent.yaml (README.md, section 6).
name: fig3-def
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
  diffusivity: 0.2
  production: 0.3
  evaporation: 0.1
time:
  dt: 1e-3
  steps: 300
render:
  every: 5
  scale: log
  range: [1e-5, 20]   # fixed, so that one colorbar serves a figure of several runs
  layers: [signal, particles, overlays]
  particle_color: single
output:
  dump_every: 50
figure:
  steps: [50, 100, 300]
