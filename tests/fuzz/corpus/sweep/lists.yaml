scene: scene.yaml
vary:
  render.range: [[0, 1], [0.5, 2]]
  agents.disks: ["0,0,0.1", "0.1,0.1,0.2"]
set:
  agents.init: disks
