# @package _global_
# direction-threshold table: delta = 2.0 m
model:
  delta: 2.0
