# @package _global_
# python train.py experiment=driving_contact     (the driving recipe selected on the val routes: driving_crossers + a label-free ground-contact head and its stop)
# `experiment=driving_crossers` with a head on F_b that says where objects stand on the ground, trained
# from the ROIs' bottom edges on flat ground (uad.labels.ground_contact: 2D boxes and calibration, no 3D
# label), and a stop that ends each plan before the first contact on its path while evaluating and
# driving (uad.model.ground_contact). The plan head is as before; the stop is the cameras' own say.
# docs/closed_loop.md, "The cameras stop the car" and "The recipe trained from scratch". Its records are fits from
# scratch (train.py experiment=driving_contact seed=<s>, about 23 min here). After the fit the run writes
# drive.yaml (`drive` below, uad.closed_loop.drive_settings): the stop threshold by the rule the val routes
# chose (the highest that cuts 5 % of the val plans inside 1 s; scripts/ground_contact_check.py --calibrate
# prints its table) and the stop's release, so a plain scripts/closed_loop.py ckpt_path=<run dir> drives the
# selected recipe. Runs from before drive.yaml: scripts/drive_settings.py <run dir>.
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
    stop_threshold: 0.5     # the fit's open-loop evaluation; its drives read drive.yaml's calibrated one
    stop_half_width: 1.0
    stop_margin: 3.0
    stop_groups: [vehicle, pedestrian]  # barriers line the road works the expert drives past
drive:
  stop_calibration: 0.05   # share of the val plans the stop cuts inside 1 s (uad.closed_loop.stop_calibration)
  calibration_batches: 80
  stop_release: {hold_ticks: 20, creep_ticks: 4}
