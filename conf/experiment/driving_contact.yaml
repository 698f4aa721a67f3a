# @package _global_
# python train.py experiment=driving_contact     (the driving recipe selected on the val routes: driving_crossers + a label-free ground-contact head and its stop)
# `experiment=driving_crossers` with a head on F_b that says where objects stand on the ground, trained
# from the ROIs' bottom edges on flat ground (uad.labels.ground_contact: 2D boxes and calibration, no 3D
# label), and a stop that ends each plan before the first contact on its path while evaluating and
# driving (uad.model.ground_contact). The plan head is as before; the stop is the cameras' own say.
# docs/closed_loop.md, "The cameras stop the car: a label-free ground-contact head". Its records are the
# driving_crossers checkpoints fine-tuned 800 steps with this config (init_from), not fits from scratch, driven
# with the stop's release the val routes chose: scripts/closed_loop.py ... 'uad_stop_release={hold_ticks:20,creep_ticks:4}'.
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
    stop_threshold: 0.5     # chosen on the val routes between 0.3 and 0.5 (a drive may set +uad_model.ground_contact.stop_threshold=<p>)
    stop_half_width: 1.0
    stop_margin: 3.0
    stop_groups: [vehicle, pedestrian]  # barriers line the road works the expert drives past
