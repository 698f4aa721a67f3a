# @package _global_
# Tab. 7 UAD*: without direction-aware learning
model:
  augment: {rotations: []}
  loss: {cons: 0.0}
