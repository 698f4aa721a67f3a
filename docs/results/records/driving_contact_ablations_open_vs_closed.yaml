# The driving recipe (experiment=driving_contact, seeds 1-3) and two ablation rows of it (L_imi only: seeds 1-2 so far;
# no rotated views: seeds 1-3), 2026-12-25, the 2-core
# AMD EPYC: Tab. 3 row 1 (python train.py -m ablation=losses experiment=driving_contact +rows/losses=imi seed=<s>) and
# Tab. 5 row 1 (python train.py -m ablation=direction experiment=driving_contact +rows/direction=none seed=<s>); the
# reference is the recipe's own fits (logs/driving/contactx_seed<s>, which both tables' full-method row reuses).
# Open loop against closed loop over these checkpoints: open-loop val (NoAvg) beside DS on routes=val_turns.
# python scripts/records_table.py docs/results/records/driving_contact_ablations_open_vs_closed.yaml
kind: rank_correlation
rows:
  - {name: "UAD, driving_contact (all five losses, rotated views), seed 1", open_loop: docs/results/records/train/driving_contact_scratch_seed1.json, closed_loop: docs/results/records/closed_loop/driving_contact_scratch_seed1_val_turns.json}
  - {name: "UAD, driving_contact (all five losses, rotated views), seed 2", open_loop: docs/results/records/train/driving_contact_scratch_seed2.json, closed_loop: docs/results/records/closed_loop/driving_contact_scratch_seed2_val_turns.json}
  - {name: "UAD, driving_contact (all five losses, rotated views), seed 3", open_loop: docs/results/records/train/driving_contact_scratch_seed3.json, closed_loop: docs/results/records/closed_loop/driving_contact_scratch_seed3_val_turns.json}
  - {name: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off), seed 1", open_loop: docs/results/records/train/ablation_losses_imi_driving_contact_seed1.json, closed_loop: docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed1_val_turns.json}
  - {name: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off), seed 2", open_loop: docs/results/records/train/ablation_losses_imi_driving_contact_seed2.json, closed_loop: docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed2_val_turns.json}
  - {name: "Tab. 5 row 1: no rotated views, no consistency, seed 1", open_loop: docs/results/records/train/ablation_direction_none_driving_contact_seed1.json, closed_loop: docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed1_val_turns.json}
  - {name: "Tab. 5 row 1: no rotated views, no consistency, seed 2", open_loop: docs/results/records/train/ablation_direction_none_driving_contact_seed2.json, closed_loop: docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed2_val_turns.json}
  - {name: "Tab. 5 row 1: no rotated views, no consistency, seed 3", open_loop: docs/results/records/train/ablation_direction_none_driving_contact_seed3.json, closed_loop: docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed3_val_turns.json}
