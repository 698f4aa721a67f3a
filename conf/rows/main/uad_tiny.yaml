# @package _global_
# Tab. 1 UAD-Tiny: the uad_tiny model (R50, 640x360, BEV 100x100, 3 encoder layers)
defaults:
  - override /model: uad_tiny
