# @package _global_
# Tab. 8 row 1: no detection head (UAD, no 3D labels)
model:
  detection_head: {enabled: false}
