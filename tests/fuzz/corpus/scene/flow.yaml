domain: {half_width: 0.75, boundary: reflect}
agents: {count: 50, init: disks, disks: [[0, 0, 0.2], [0.3, 0.3, 0.1]]}
