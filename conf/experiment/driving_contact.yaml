# @package _global_
# python train.py experiment=driving_contact     (the driving recipe selected on the val routes: driving_crossers + a label-free ground-contact head and its stop)
# `experiment=driving_crossers` with a head on F_b that says where objects stand on the ground, trained
# from the ROIs' bottom edges on flat ground (uad.labels.ground_contact: 2D boxes and calibration, no 3D
# label), and a stop that ends each plan before the first contact on its path while evaluating and
# driving (uad.model.ground_contact). The plan head is as before; the stop is the cameras' own say.
# docs/closed_loop.md, "The cameras stop the car" and "The recipe trained from scratch". Its records are fits from
# scratch (train.py experiment=driving_contact seed=<s>, about 23 min here), each driven with its own threshold
# (the rule the val routes chose: scripts/ground_contact_check.py --run <run dir> --batches 80 --calibrate 0.05)
# and the stop's release: scripts/closed_loop.py ckpt_path=<run dir> +uad_model.ground_contact.stop_threshold=<p>
# 'uad_stop_release={hold_ticks:20,creep_ticks:4}' ...
defaults:
  - driving_crossers

tags: [synthetic, cpu, driving, target_point, path_read, crossers, ground_contact]
model:
  ground_contact:
    enabled: true
    weight: 1.0
    pos_weight: 10.0
    ground_z: -2.5          # the ground under rig=stp3's LiDAR (conf/rig/stp3.yaml: lidar z 2.5 m)
    upsample: 4             # a 0.5 m contact map over the 2 m cells of F_b
    stop_threshold: 0.5     # training-time evaluation; a drive sets the calibrated one (+uad_model.ground_contact.stop_threshold=<p>)
    stop_half_width: 1.0
    stop_margin: 3.0
    stop_groups: [vehicle, pedestrian]  # barriers line the road works the expert drives past
