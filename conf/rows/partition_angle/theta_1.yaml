# @package _global_
# partition-angle table: theta = 1 deg (K = 360)
model:
  theta: 1.0
