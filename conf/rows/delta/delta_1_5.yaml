# @package _global_
# direction-threshold table: delta = 1.5 m
model:
  delta: 1.5
