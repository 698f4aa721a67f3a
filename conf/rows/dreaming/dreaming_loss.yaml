# @package _global_
# Tab. 4 row 3: dreaming loss only
model:
  decoder: {circular_update: false}
  loss: {drm: 0.1}
