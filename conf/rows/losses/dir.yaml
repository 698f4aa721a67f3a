# @package _global_
# Tab. 3 row 4: L_imi + L_dir
model:
  loss: {spat: 0.0, drm: 0.0, imi: 1.0, dir: 2.0, cons: 0.0}
