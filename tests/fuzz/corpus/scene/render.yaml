render:
  width: 64
  height: 48
  layers: [signal, density, links, particles, overlays]
  range: [0.1, 2.5]
  scale: log
  particle_rgb: [1, 0.5, 0]
  colormap: magma
video:
  enabled: false
