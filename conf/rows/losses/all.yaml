# @package _global_
# Tab. 3 row 6: all five losses (UAD)
model:
  loss: {spat: 2.0, drm: 0.1, imi: 1.0, dir: 2.0, cons: 1.0}
