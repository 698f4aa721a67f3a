# @package _global_
# partition-angle table: theta = 4 deg (K = 90)
model:
  theta: 4.0
