# @package _global_
# backbone table: resnet101, pretrained weights coco (local file <weights_dir>/resnet101_coco.pth)
model:
  backbone: {name: resnet101, pretrained: coco, frozen_stages: 1, norm_eval: true}
