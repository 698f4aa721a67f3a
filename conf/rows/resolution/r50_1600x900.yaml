# @package _global_
# resolution table row 5: R50, 1600x900, BEV 200x200
defaults:
  - override /model: uad_base
# the values repeat the model config so that they win over an experiment's own (e.g. synthetic's image size)
model:
  backbone: {name: resnet50}
  image_size: [900, 1600]
  bev_size: 200
