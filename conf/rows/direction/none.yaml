# @package _global_
# Tab. 5 row 1: no directional augmentation, no consistency
model:
  augment: {rotations: []}
  loss: {cons: 0.0}
