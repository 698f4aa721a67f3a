# @package _global_
# python train.py experiment=driving_path     (the driving recipe selected on the val routes until driving_crossers)
# `experiment=driving_target` with the three planner choices the validation routes selected
# (docs/closed_loop.md, "The head reads the BEV along the prior's path"): the plan is the frozen
# target-point MLP's (fitted on the same data) plus the head's correction, imitation weighted by how
# far the expert's future lies from that prior's plan, and the head reads F_b at the prior's waypoints.
# Not the paper's head: its rows sit beside the target_point_mlp baseline it starts from.
defaults:
  - driving_target

tags: [synthetic, cpu, driving, target_point, path_read]
model:
  planner:
    prior: target_point_mlp
    prior_residual_weight: 1.0
    path_read: true
