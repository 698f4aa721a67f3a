# @package _global_
# direction-threshold table: delta = 1.2 m
model:
  delta: 1.2
