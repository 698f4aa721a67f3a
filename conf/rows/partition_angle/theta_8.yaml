# @package _global_
# partition-angle table: theta = 8 deg (K = 45)
model:
  theta: 8.0
