# @package _global_
# Tab. 5 row 2: directional augmentation only
model:
  augment: {rotations: [90, 180, 270]}
  loss: {cons: 0.0}
