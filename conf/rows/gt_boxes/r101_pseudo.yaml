# @package _global_
# GT-boxes table: resnet101, pseudo ROIs (the experiment's detector)
model:
  backbone: {name: resnet101}
