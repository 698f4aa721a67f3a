# @package _global_
# Tab. 4 row 1: no circular update, no dreaming loss
model:
  decoder: {circular_update: false}
  loss: {drm: 0.0}
