# @package _global_
# Tab. 5 row 3: augmentation + consistency (UAD)
model:
  augment: {rotations: [90, 180, 270]}
  loss: {cons: 1.0}
