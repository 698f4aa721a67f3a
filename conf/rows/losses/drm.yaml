# @package _global_
# Tab. 3 row 3: L_imi + L_drm
model:
  loss: {spat: 0.0, drm: 0.1, imi: 1.0, dir: 0.0, cons: 0.0}
