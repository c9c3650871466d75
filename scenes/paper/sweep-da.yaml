# The paper's Fig. 3 question as a sweep: how many structures form against
# the agents' diffusivity Da, over five seeds a value. The paper ran two
# values (1e-2 and 1e-1) once each; this runs five from 1e-3 to 1e-1. The
# scene is Fig. 5's literal one (fig5-learn-agent.yaml: Fig. 3 d-f's
# emergence with h_min = 0.12, the per-agent deposit, and the detection,
# learning after 40 steps; on the per-patch deposit's discs the detection
# chains every disc into one structure, README.md section 6), 300 steps,
# one small frame at the
# end of each run for the montage, particles dumped at step 300 for
# analyze.py (density groups: `analyze.py groups RUN --steps 300`).
#   taxis sweep scenes/paper/sweep-da.yaml      (DIR: out/sweep-da)
scene: fig5-learn-agent.yaml
set:
  render.every: 300
  render.width: 256
  render.height: 256
  video.enabled: false
  figure.plots: false
  figure.steps: []
  output.dump_every: 300
vary:
  agents.diffusivity: [1e-3, 3e-3, 1e-2, 3e-2, 1e-1]
seeds: 5
