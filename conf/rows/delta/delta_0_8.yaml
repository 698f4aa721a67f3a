# @package _global_
# direction-threshold table: delta = 0.8 m
model:
  delta: 0.8
