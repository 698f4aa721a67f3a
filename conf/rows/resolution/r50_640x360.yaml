# @package _global_
# resolution table row 4: R50, 640x360, BEV 100x100 (the UAD-Tiny model)
defaults:
  - override /model: uad_tiny
