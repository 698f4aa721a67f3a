# @package _global_
# backbone table: resnet101, pretrained weights imagenet (local file <weights_dir>/resnet101_imagenet.pth)
model:
  backbone: {name: resnet101, pretrained: imagenet, frozen_stages: 1, norm_eval: true}
