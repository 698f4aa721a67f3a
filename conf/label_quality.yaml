# Sector recall / precision of the pretext labels against visible GT objects:
#   python scripts/label_quality.py [data=synthetic] [model=uad_synthetic] [split=val] [limit=40] [misses=true]
defaults:
  - _self_
  - data: synthetic
  # the labels are measured for this model: its image size (which the data config follows through
  # ${model.image_size}) and its BEV grid and partition angle (bev_size, half_range, theta below)
  - model: uad_synthetic
  - detector@sources.gt2d: gt2d
  - detector@sources.simulated: simulated
  - paths: default
  - hydra: default
  - optional local: default

task_name: label_quality
run_name: ${hydra:runtime.choices.data}
# the dataset is built without a labeler; the sources below are evaluated side by side
labels: null
split: val
# number of samples (null = the whole split)
limit: 40
# label grid and partition: the model's (M is built on the model's BEV grid, Y_obj on its sectors)
bev_size: ${model.bev_size}
half_range: ${model.half_range}
theta: ${model.theta}
pillar_heights: [-1.5, -0.5, 0.5, 1.5, 2.5]
prompts: [vehicle, pedestrian, barrier]
# confidence thresholds evaluated for sources with real scores (gt2d always scores 1.0)
thresholds: [0.30, 0.35, 0.40]
# a GT object counts as visible when one of its 2D boxes is visible by more than this fraction
min_visible: 0.0
# also break down why gt2d without the rule filter (perfect 2D boxes) misses sectors
misses: false
seed: 42  # the data config's shuffling seed reads it
