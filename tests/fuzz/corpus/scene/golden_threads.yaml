# golden: enough agents (2100 >= the 2048 of the parallel phases) that
# --threads 1 and --threads 2 take different code paths; both must match
# the same references. 256x256, 30 steps.
agents:
  count: 2100
  h_min: 0.005
signal:
  patches: 40
detection:
  enabled: true
  learn_after: 5
time:
  steps: 30
  seed: 5
  cfl_action: clamp
render:
  width: 256
  height: 256
  every: 15
video:
  enabled: false
figure:
  plots: false
