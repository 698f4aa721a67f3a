# @package _global_
# python train.py experiment=driving      (the closed-loop driving recipe; docs/closed_loop.md)
# The full method of experiment=synthetic (all five losses, the direction-aware views, the diamond
# inputs) trained on the clean train split plus recovery drives: the expert driven through the
# controller with disturbances, each tick labelled with its plan from the actual state. Sized for
# learning per CPU-minute: the ST-P3 rig (the paper's CARLA setting: front, front-left, front-right,
# back), the ImageNet trunk frozen with its features cached (the FPN neck and everything after it
# train), rendered samples cached on disk, no evaluation rasters on training samples.
defaults:
  - synthetic

tags: [synthetic, cpu, driving]
data:
  dataset:
    cache_dir: ${paths.log_dir}/cache/synthetic
    scene_cache: 256
    raster_splits: [val, test] # no training step reads occupancy or the road boundary
    rig: stp3
    recovery: # uad.closed_loop.recovery.RecoveryConfig (disturbance: +data.dataset.recovery.disturbance.*)
      episodes: 48
      town_seed: 1001
      first_index: 1000
      length: 150.0
      min_turns: 1
      share: 1.0
      seed: 0
      workers: 2
      dir: ${paths.log_dir}/driven
model:
  backbone:
    frozen_stages: 4  # the whole trunk (Lite0's five stages); the FPN neck trains
    trunk_cache: 60000    # at most about 2.4 GB; the driving data hold about 30,000 distinct images
trainer:
  max_steps: 2200
  max_time: "00:01:00:00"
