# @package _global_
# partition-angle table: theta = 30 deg (K = 12)
model:
  theta: 30.0
