agents:
  count: 10
