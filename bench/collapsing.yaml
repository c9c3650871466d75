# The collapsing state of bench/states.sh and bench/peer_numpy.py: 10^5
# agents under the model's defaults (periodic, netlogo signal, per-agent
# deposit, cubic kernel), whose groups collapse (docs/MODEL.md 3), with the
# difference gradient and clamped moves (the plain gradient drives the
# clamped agents onto one point: docs/MODEL.md 2.5).
name: collapsing
agents:
  count: 100000
  mass: 1e-5
signal:
  gradient: difference
render:
  enabled: false
figure:
  steps: []
time:
  steps: 300
  cfl_action: clamp
