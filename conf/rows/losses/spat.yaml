# @package _global_
# Tab. 3 row 2: L_imi + L_spat
model:
  loss: {spat: 2.0, drm: 0.0, imi: 1.0, dir: 0.0, cons: 0.0}
