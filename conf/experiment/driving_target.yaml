# @package _global_
# python train.py experiment=driving_target     (the driving recipe + the route's target point)
# `experiment=driving` with one more non-camera input: the route's point 20 m of arc length ahead,
# in the planning frame (uad.data.synthetic.target_point), as the CARLA leaderboard's global plan
# gives TransFuser, TCP and LBC. Not the paper's input: its rows are set beside the baselines that
# read it too (target_point_mlp), never beside the camera-and-ego-status rows (docs/closed_loop.md).
defaults:
  - driving

tags: [synthetic, cpu, driving, target_point]
data:
  dataset:
    target_point: 20.0
model:
  use_target_point: true
baseline: [mean_trajectory, constant_velocity, ego_motion_mlp, ego_state_mlp, target_point_mlp]
