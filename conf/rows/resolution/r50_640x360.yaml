# @package _global_
# resolution table row 4: R50, 640x360, BEV 100x100 (the UAD-Tiny model)
defaults:
  - override /model: uad_tiny
# the values repeat the model config so that they win over an experiment's own (e.g. synthetic's image size)
model:
  backbone: {name: resnet50}
  image_size: [360, 640]
  bev_size: 100
  encoder: {layers: 3}
