# The driving recipe (experiment=driving_contact, seeds 1-3) and two ablation rows of it (L_imi only: seeds 1-2 so far;
# no rotated views: seeds 1-3), 2026-12-25, the 2-core
# AMD EPYC: Tab. 3 row 1 (python train.py -m ablation=losses experiment=driving_contact +rows/losses=imi seed=<s>) and
# Tab. 5 row 1 (python train.py -m ablation=direction experiment=driving_contact +rows/direction=none seed=<s>); the
# reference is the recipe's own fits (logs/driving/contactx_seed<s>, which both tables' full-method row reuses).
# Each checkpoint driven once on routes=val_turns (the val town's routes with 3 turns or more) with its drive.yaml
# (stop threshold calibrated on its val split, the release): python scripts/drive_ablation.py <multirun> --tag
# cl_val_turns routes=val_turns workers=2 animate=false
# python scripts/records_table.py docs/results/records/driving_contact_ablations_val_turns.yaml
rows:
  - name: "UAD, driving_contact (all five losses, rotated views)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_scratch_seed1_val_turns.json, docs/results/records/closed_loop/driving_contact_scratch_seed2_val_turns.json, docs/results/records/closed_loop/driving_contact_scratch_seed3_val_turns.json]
  - name: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off)"
    agent: uad
    records: [docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed1_val_turns.json, docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed2_val_turns.json]
  - name: "Tab. 5 row 1: no rotated views, no consistency"
    agent: uad
    records: [docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed1_val_turns.json, docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed2_val_turns.json, docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed3_val_turns.json]
  - name: "UAD, driving_contact (all five losses, rotated views), seeds 1-2 (imi's seeds)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_scratch_seed1_val_turns.json, docs/results/records/closed_loop/driving_contact_scratch_seed2_val_turns.json]
compare:
  - {a: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off)", b: "UAD, driving_contact (all five losses, rotated views), seeds 1-2 (imi's seeds)"}
  - {a: "Tab. 5 row 1: no rotated views, no consistency", b: "UAD, driving_contact (all five losses, rotated views)"}
