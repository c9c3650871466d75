signal:
  scheme: pde
  diffusivity: 0.2
  patches: 50
detection:
  enabled: true
  learn_after: 5
  zone_rule: min
