# @package _global_
# Tab. 4 row 4: circular update + dreaming loss (UAD)
model:
  decoder: {circular_update: true}
  loss: {drm: 0.1}
