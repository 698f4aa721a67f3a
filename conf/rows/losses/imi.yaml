# @package _global_
# Tab. 3 row 1: L_imi only
model:
  loss: {spat: 0.0, drm: 0.0, imi: 1.0, dir: 0.0, cons: 0.0}
