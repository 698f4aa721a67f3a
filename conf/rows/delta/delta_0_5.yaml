# @package _global_
# direction-threshold table: delta = 0.5 m
model:
  delta: 0.5
