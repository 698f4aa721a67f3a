# @package _global_
# partition-angle table: theta = 2 deg (K = 180)
model:
  theta: 2.0
