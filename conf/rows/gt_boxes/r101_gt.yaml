# @package _global_
# GT-boxes table: resnet101, GT 2D boxes as ROIs
defaults:
  - override /detector: gt2d
model:
  backbone: {name: resnet101}
