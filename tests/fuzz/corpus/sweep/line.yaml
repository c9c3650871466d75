scene: scene.yaml
vary:
  agents.diffusivity: [1e-3, 1e-2]
seeds: 2
set:
  render.enabled: false
