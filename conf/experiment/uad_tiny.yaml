# @package _global_
# python train.py experiment=uad_tiny trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# UAD-Tiny (VAD-Tiny setting): ResNet-50, 640x360, BEV 100x100; otherwise as uad_base.
defaults:
  - uad_base
  - override /model: uad_tiny

tags: [nuscenes, uad_tiny]
