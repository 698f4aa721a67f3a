# @package _global_
# python train.py experiment=driving_crossers     (the driving recipe selected on the val routes until driving_contact, 2026-12-25)
# driving_path on train scenes with more pedestrians crossing (docs/closed_loop.md, "More pedestrians crossing
# in the training data"): val DS 57.4 against 55.0 at seeds 1-3, all of it its prior's (the plan head is dead).
# `experiment=driving_path` with three more pedestrians crossing the ego's route in every train scene and
# every recovery drive (`data.dataset.crossers`, `data.dataset.recovery.crossers`): the expert's speed
# is then limited by a pedestrian on 14.8 % of the clean train samples instead of 4.4 %
# (`python scripts/data_stats.py --split train --crossers 3`), the situation only the cameras resolve.
# Val and test scenes and every closed-loop route set are untouched.
defaults:
  - driving_path

tags: [synthetic, cpu, driving, target_point, path_read, crossers]
data:
  dataset:
    crossers: 3
    recovery:
      crossers: 3
