--set time.steps=3
scene: scene.yaml
set:
  time.steps: 2
  name: "café \x85 \u2028"
vary:
  agents.diffusivity: ["1e-3", "1e-2"]
seeds: [4, 5]
