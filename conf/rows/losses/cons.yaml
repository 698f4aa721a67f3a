# @package _global_
# Tab. 3 row 5: L_imi + L_cons
model:
  loss: {spat: 0.0, drm: 0.0, imi: 1.0, dir: 0.0, cons: 1.0}
