# @package _global_
# GT-boxes table: resnet50, pseudo ROIs (the experiment's detector)
model:
  backbone: {name: resnet50}
