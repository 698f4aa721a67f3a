# The driving recipe (experiment=driving_contact) and ablation rows of it, 2026-12-25, the 2-core AMD EPYC:
#   UAD, driving_contact (all five losses, rotated views, consistency): seeds 1-3, python train.py experiment=driving_contact seed=<s>
#   Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off): seeds 1-3, python train.py -m ablation=losses experiment=driving_contact +rows/losses=imi seed=<s>
#   Tab. 5 row 1: no rotated views, no consistency: seeds 1-3, python train.py -m ablation=direction experiment=driving_contact +rows/direction=none seed=<s>
#   Tab. 5 row 2: rotated views, no consistency: seeds 1-3, python train.py -m ablation=direction experiment=driving_contact +rows/direction=augment seed=<s>
# Every full-method row of Tab. 3 / 5 / 7 reuses the recipe's own fits (logs/driving/contactx_seed<s>); Tab. 7's
# UAD* is Tab. 5 row 1 (the same resolved config, reused).
# Open loop against closed loop over these checkpoints: open-loop val (NoAvg) beside DS on routes=default.
# python scripts/records_table.py docs/results/records/driving_contact_ablations_open_vs_closed_default.yaml
kind: rank_correlation
rows:
  - {name: "UAD, driving_contact (all five losses, rotated views, consistency), seed 1", open_loop: docs/results/records/train/driving_contact_scratch_seed1.json, closed_loop: docs/results/records/closed_loop/driving_contact_scratch_seed1_default_plain.json}
  - {name: "UAD, driving_contact (all five losses, rotated views, consistency), seed 2", open_loop: docs/results/records/train/driving_contact_scratch_seed2.json, closed_loop: docs/results/records/closed_loop/driving_contact_scratch_seed2_default_plain.json}
  - {name: "UAD, driving_contact (all five losses, rotated views, consistency), seed 3", open_loop: docs/results/records/train/driving_contact_scratch_seed3.json, closed_loop: docs/results/records/closed_loop/driving_contact_scratch_seed3_default_plain.json}
  - {name: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off), seed 1", open_loop: docs/results/records/train/ablation_losses_imi_driving_contact_seed1.json, closed_loop: docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed1_default.json}
  - {name: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off), seed 2", open_loop: docs/results/records/train/ablation_losses_imi_driving_contact_seed2.json, closed_loop: docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed2_default.json}
  - {name: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off), seed 3", open_loop: docs/results/records/train/ablation_losses_imi_driving_contact_seed3.json, closed_loop: docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed3_default.json}
  - {name: "Tab. 5 row 1: no rotated views, no consistency, seed 1", open_loop: docs/results/records/train/ablation_direction_none_driving_contact_seed1.json, closed_loop: docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed1_default.json}
  - {name: "Tab. 5 row 1: no rotated views, no consistency, seed 2", open_loop: docs/results/records/train/ablation_direction_none_driving_contact_seed2.json, closed_loop: docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed2_default.json}
  - {name: "Tab. 5 row 1: no rotated views, no consistency, seed 3", open_loop: docs/results/records/train/ablation_direction_none_driving_contact_seed3.json, closed_loop: docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed3_default.json}
  - {name: "Tab. 5 row 2: rotated views, no consistency, seed 1", open_loop: docs/results/records/train/ablation_direction_augment_driving_contact_seed1.json, closed_loop: docs/results/records/closed_loop/ablation_direction_augment_driving_contact_seed1_default.json}
  - {name: "Tab. 5 row 2: rotated views, no consistency, seed 2", open_loop: docs/results/records/train/ablation_direction_augment_driving_contact_seed2.json, closed_loop: docs/results/records/closed_loop/ablation_direction_augment_driving_contact_seed2_default.json}
  - {name: "Tab. 5 row 2: rotated views, no consistency, seed 3", open_loop: docs/results/records/train/ablation_direction_augment_driving_contact_seed3.json, closed_loop: docs/results/records/closed_loop/ablation_direction_augment_driving_contact_seed3_default.json}
