agents:
  init: disks
  disks: "0,0,0.1; 0.2,0.2,0.05"
