# @package _global_
# Tab. 4 row 2: circular update only
model:
  decoder: {circular_update: true}
  loss: {drm: 0.0}
