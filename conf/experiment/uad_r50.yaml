# @package _global_
# python train.py experiment=uad_r50 trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# UAD with a ResNet-50 backbone at the full 1600x900 / 200x200 setting (resolution table, row 5).
defaults:
  - uad_base

tags: [nuscenes, uad_r50]
model:
  backbone:
    name: resnet50
