# @package _global_
# resolution table row 6: R101, 1600x900, BEV 200x200 (UAD)
defaults:
  - override /model: uad_base
