# @package _global_
# partition-angle table: theta = 15 deg (K = 24)
model:
  theta: 15.0
