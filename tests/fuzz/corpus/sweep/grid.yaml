scene: scene.yaml
vary:
  agents.diffusivity: [1e-3, 1e-2]
  agents.sensitivity: [0.1, 0.2, 0.3]
seeds: [1, 5, 9]
