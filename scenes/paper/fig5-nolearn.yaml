# Paper Fig. 5 a-d: detection without learning (mu = 0), only the
# instantaneous similarity; rho = 0.3, rho' = 0.1, lambda = 1. Run on the
# Fig. 3 d-f emergence (Da = 1e-2, h_min = 0.12 as support radius), where the
# groups are well separated. The paper does not give the snapshot steps;
# four panels at 50, 100, 200, 300 steps.
# Signal: each patch holding agents gains alpha max u_i once a step
# (signal.deposit: patch), and the spiky kernel drives the diffusion: the
# groups are flat discs with a sharp edge, as in the paper; the literal
# reading is fig5-nolearn-agent.yaml (README.md, section 6).
# Detection reads similarity against each agent's zone maximum and links
# only pairs of similar density (detection.similarity, detection.pairs):
# the reading under which structures match the density groups (README.md,
# section 6).
name: fig5-nolearn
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
  learning: false
  lambda: 1
  rho: 0.3
  rho_prime: 0.1
  similarity: zone   # S_ij over each agent's zone maximum M_i (docs/MODEL.md 6)
  pairs: similar     # only pairs of similar density count and link
time:
  dt: 1e-3
  steps: 300
render:
  every: 5
  scale: log
  range: [1e-5, 20]   # fixed, so that one colorbar serves a figure of several runs
  layers: [signal, structures, links, particles, overlays]
  particle_color: structure
output:
  dump_every: 50
figure:
  steps: [50, 100, 200, 300]
