# Open loop against closed loop over every UAD checkpoint with both records: its open-loop val numbers
# (train.py's final evaluation, NoAvg, 320 val samples) beside its DS on the validation routes
# (routes=val, town seed 6006), and Spearman's rho of each with DS over the checkpoints.
# python scripts/records_table.py docs/results/records/open_vs_closed_val.yaml
kind: rank_correlation
rows:
  - {name: "driving, 2200 steps, seed 1", open_loop: docs/results/records/train/driving_2200_seed1.json, closed_loop: docs/results/records/closed_loop/driving_2200_seed1_val_uad.json}
  - {name: "driving, 4400 steps, seed 1", open_loop: docs/results/records/train/driving_4400_seed1.json, closed_loop: docs/results/records/closed_loop/driving_4400_seed1_val_uad.json}
  - {name: "driving_target, seed 1", open_loop: docs/results/records/train/driving_target_seed1.json, closed_loop: docs/results/records/closed_loop/driving_target_seed1_val_uad.json}
  - {name: "driving_target + prior, seed 1", open_loop: docs/results/records/train/driving_target_prior_seed1.json, closed_loop: docs/results/records/closed_loop/driving_target_prior_seed1_val_uad.json}
  - {name: "driving_target + prior, seed 2", open_loop: docs/results/records/train/driving_target_prior_seed2.json, closed_loop: docs/results/records/closed_loop/driving_target_prior_seed2_val.json}
  - {name: "driving_target + prior, seed 3", open_loop: docs/results/records/train/driving_target_prior_seed3.json, closed_loop: docs/results/records/closed_loop/driving_target_prior_seed3_val.json}
  - {name: "driving_target + prior, residual weight 1, seed 1", open_loop: docs/results/records/train/driving_target_rw1_seed1.json, closed_loop: docs/results/records/closed_loop/driving_target_rw1_seed1_val.json}
  - {name: "driving_target + prior, residual weight 1, seed 2", open_loop: docs/results/records/train/driving_target_rw1_seed2.json, closed_loop: docs/results/records/closed_loop/driving_target_rw1_seed2_val.json}
  - {name: "driving_target + prior, residual weight 1, seed 3", open_loop: docs/results/records/train/driving_target_rw1_seed3.json, closed_loop: docs/results/records/closed_loop/driving_target_rw1_seed3_val.json}
  - {name: "driving_target + prior, residual weight 1, leaky head, seed 1", open_loop: docs/results/records/train/driving_target_leaky_seed1.json, closed_loop: docs/results/records/closed_loop/driving_target_leaky_seed1_val.json}
  - {name: "driving_target + prior, residual weight 1, leaky head, seed 2", open_loop: docs/results/records/train/driving_target_leaky_seed2.json, closed_loop: docs/results/records/closed_loop/driving_target_leaky_seed2_val.json}
  - {name: "driving_target + prior, residual weight 1, leaky head, seed 3", open_loop: docs/results/records/train/driving_target_leaky_seed3.json, closed_loop: docs/results/records/closed_loop/driving_target_leaky_seed3_val.json}
  - {name: "driving_target + prior, residual weight 1, 4000 steps, seed 1", open_loop: docs/results/records/train/driving_target_s4k_seed1.json, closed_loop: docs/results/records/closed_loop/driving_target_s4k_seed1_val.json}
  - {name: "driving_target + prior, residual weight 1, 4000 steps, seed 2", open_loop: docs/results/records/train/driving_target_s4k_seed2.json, closed_loop: docs/results/records/closed_loop/driving_target_s4k_seed2_val.json}
  - {name: "driving_target + prior, residual weight 1, path read, seed 1", open_loop: docs/results/records/train/driving_target_path_seed1.json, closed_loop: docs/results/records/closed_loop/driving_target_path_seed1_val.json}
  - {name: "driving_target + prior, residual weight 1, path read, seed 2", open_loop: docs/results/records/train/driving_target_path_seed2.json, closed_loop: docs/results/records/closed_loop/driving_target_path_seed2_val.json}
  - {name: "driving_target + prior, residual weight 1, path read, seed 3", open_loop: docs/results/records/train/driving_target_path_seed3.json, closed_loop: docs/results/records/closed_loop/driving_target_path_seed3_val.json}
  - {name: "driving_target + prior, residual weight 1, path read, braking mode, seed 1", open_loop: docs/results/records/train/driving_target_brake_seed1.json, closed_loop: docs/results/records/closed_loop/driving_target_brake_seed1_val.json}
  - {name: "driving_target + prior, residual weight 1, path read, braking mode, seed 2", open_loop: docs/results/records/train/driving_target_brake_seed2.json, closed_loop: docs/results/records/closed_loop/driving_target_brake_seed2_val.json}
  - {name: "driving_target + prior, residual weight 1, path read, braking mode (pos. weight 11), seed 2", open_loop: docs/results/records/train/driving_target_brake_pw11_seed2.json, closed_loop: docs/results/records/closed_loop/driving_target_brake_pw11_seed2_val.json}
  - {name: "driving_path (retrained 2026-12-24), seed 1", open_loop: docs/results/records/train/driving_path_seed1.json, closed_loop: docs/results/records/closed_loop/driving_path_seed1_val.json}
  - {name: "driving_path (retrained 2026-12-24), seed 2", open_loop: docs/results/records/train/driving_path_seed2.json, closed_loop: docs/results/records/closed_loop/driving_path_seed2_val.json}
  - {name: "driving_path (retrained 2026-12-24), seed 3", open_loop: docs/results/records/train/driving_path_seed3.json, closed_loop: docs/results/records/closed_loop/driving_path_seed3_val.json}
