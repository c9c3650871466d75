scene: scene.yaml
