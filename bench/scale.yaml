# The scale runs of bench/HISTORY.md through the command: the model's
# defaults (as taxis_bench's, detection off), uniform start, no frames;
# set agents.count, agents.mass = 1/count and time.steps with --set. The
# gradient is the difference form: with the plain one the agents pile onto
# the patch centres at 10^6 and a run stops with h = 0.
name: scale
agents:
  count: 1000000
  mass: 1e-6
signal:
  gradient: difference
render:
  enabled: false
figure:
  steps: []
time:
  steps: 2
  cfl_action: clamp
