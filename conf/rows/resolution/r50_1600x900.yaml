# @package _global_
# resolution table row 5: R50, 1600x900, BEV 200x200
defaults:
  - override /model: uad_base
model:
  backbone: {name: resnet50}
