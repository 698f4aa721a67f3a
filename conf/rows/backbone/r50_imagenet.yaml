# @package _global_
# backbone table: resnet50, pretrained weights imagenet (local file <weights_dir>/resnet50_imagenet.pth)
model:
  backbone: {name: resnet50, pretrained: imagenet, frozen_stages: 1, norm_eval: true}
