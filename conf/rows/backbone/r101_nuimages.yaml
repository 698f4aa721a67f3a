# @package _global_
# backbone table: resnet101, pretrained weights nuimages (local file <weights_dir>/resnet101_nuimages.pth)
model:
  backbone: {name: resnet101, pretrained: nuimages, frozen_stages: 1, norm_eval: true}
