# @package _global_
# The base of every ablation table: the paper's full method, also at CPU scale (experiment=synthetic
# turns the direction-aware views off for `make train`). Rows that ablate a part set their own value.
model:
  augment:
    rotations: [90, 180, 270]
