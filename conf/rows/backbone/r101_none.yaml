# @package _global_
# backbone table: resnet101, no pre-training (random init, every stage trained)
model:
  backbone: {name: resnet101, pretrained: none, frozen_stages: -1, norm_eval: false}
