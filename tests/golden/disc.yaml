# golden: one disc of the paper's Fig. 3-f (Da = 1e-2, h_min = 0.12 as
# support, spiky diffusion kernel, the per-patch deposit), zoomed so that its
# interior is visible: 150 agents of the paper's mass start in a disc of
# radius 0.03 and settle by step 100 into a disc of R95 ~ 0.0047 with a flat
# interior and a denser rim, centred on the patch corner (0, 0). The window
# is the 2 x 2 patches about it (zoom 50). With signal.deposit = agent the
# same start collapses (golden_neg_disc_agent).
name: disc
agents:
  count: 150
  mass: 4e-4
  diffusivity: 1e-2
  sensitivity: 0.1
  h_min: 0.12
  diffusion_kernel: spiky
  init: disks
  disks: [[0.0, 0.0, 0.03]]
signal:
  patches: 100
  scheme: netlogo
  deposit: patch
time:
  steps: 300
  seed: 5
render:
  width: 320
  height: 320
  every: 100
  view: [0.0, 0.0, 0.01]
  layers: [signal, particles, overlays]
  scale: log
  range: [1, 20]
  particle_radius: 0.00015
  particle_color: single
video:
  enabled: false
figure:
  steps: [0, 100, 300]
  plots: false
