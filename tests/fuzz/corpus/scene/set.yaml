--set agents.count=20
agents:
  mass: 0.01
