# @package _global_
# Tab. 7 UAD: with direction-aware learning
model:
  augment: {rotations: [90, 180, 270]}
  loss: {cons: 1.0}
