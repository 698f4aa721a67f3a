# @package _global_
# resolution table row 6: R101, 1600x900, BEV 200x200 (UAD)
defaults:
  - override /model: uad_base
# the values repeat the model config so that they win over an experiment's own (e.g. synthetic's image size)
model:
  backbone: {name: resnet101}
  image_size: [900, 1600]
  bev_size: 200
