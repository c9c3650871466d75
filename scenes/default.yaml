# A short aggregation run with structure detection, read as the paper's
# figures show it: 2500 agents gather on the signal they produce (netlogo
# scheme, 100 x 100 patches, the paper's Fig. 3 rates at Da = 1e-2, h_min as
# in Fig. 3 d-f). Each patch holding agents gains alpha max u_i once a step
# (signal.deposit: patch) and the spiky kernel drives the diffusion, so the
# groups are flat discs with a sharp edge; the Hopfield detection, read as
# the Fig. 5 scenes read it (zone similarity, similar pairs), links the
# agents of each disc into one structure after 40 steps of learning. The Courant number
# stays below 0.1 (time.cfl_limit is 1) for Da from 1e-2 to 1e-1, so the
# rates can be varied without touching dt. The literal per-agent deposit is
# scenes/paper/fig3-def-agent.yaml.
name: default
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
detection:
  enabled: true
  learning: true
  learn_after: 40
  similarity: zone   # S_ij over each agent's zone maximum (docs/MODEL.md 6)
  pairs: similar     # only agents of similar density link: a disc is a structure
time:
  dt: 1e-3
  steps: 300
  seed: 1
render:
  width: 512
  height: 430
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
