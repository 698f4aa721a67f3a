# The driving recipe (experiment=driving_contact) and ablation rows of it, 2026-12-25, the 2-core AMD EPYC:
#   UAD, driving_contact (all five losses, rotated views, consistency): seeds 1-3, python train.py experiment=driving_contact seed=<s>
#   Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off): seeds 1-3, python train.py -m ablation=losses experiment=driving_contact +rows/losses=imi seed=<s>
#   Tab. 5 row 1: no rotated views, no consistency: seeds 1-3, python train.py -m ablation=direction experiment=driving_contact +rows/direction=none seed=<s>
#   Tab. 5 row 2: rotated views, no consistency: seeds 1-3, python train.py -m ablation=direction experiment=driving_contact +rows/direction=augment seed=<s>
# Every full-method row of Tab. 3 / 5 / 7 reuses the recipe's own fits (logs/driving/contactx_seed<s>); Tab. 7's
# UAD* is Tab. 5 row 1 (the same resolved config, reused).
# Closed loop, routes=default (the test town's 10 routes of 250 m; reported, never tuned on).
# Each checkpoint driven once with its drive.yaml (stop threshold calibrated on its val split, the release):
# python scripts/drive_ablation.py <multirun> --tag cl_default routes=default workers=2 animate=false
# python scripts/records_table.py docs/results/records/driving_contact_ablations_default.yaml
rows:
  - name: "UAD, driving_contact (all five losses, rotated views, consistency)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_scratch_seed1_default_plain.json, docs/results/records/closed_loop/driving_contact_scratch_seed2_default_plain.json, docs/results/records/closed_loop/driving_contact_scratch_seed3_default_plain.json]
  - name: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off)"
    agent: uad
    records: [docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed1_default.json, docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed2_default.json, docs/results/records/closed_loop/ablation_losses_imi_driving_contact_seed3_default.json]
  - name: "Tab. 5 row 1: no rotated views, no consistency"
    agent: uad
    records: [docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed1_default.json, docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed2_default.json, docs/results/records/closed_loop/ablation_direction_none_driving_contact_seed3_default.json]
  - name: "Tab. 5 row 2: rotated views, no consistency"
    agent: uad
    records: [docs/results/records/closed_loop/ablation_direction_augment_driving_contact_seed1_default.json, docs/results/records/closed_loop/ablation_direction_augment_driving_contact_seed2_default.json, docs/results/records/closed_loop/ablation_direction_augment_driving_contact_seed3_default.json]
compare:
  - {a: "Tab. 3 row 1: L_imi only (L_spat, L_drm, L_dir, L_cons off)", b: "UAD, driving_contact (all five losses, rotated views, consistency)"}
  - {a: "Tab. 5 row 1: no rotated views, no consistency", b: "UAD, driving_contact (all five losses, rotated views, consistency)"}
  - {a: "Tab. 5 row 2: rotated views, no consistency", b: "UAD, driving_contact (all five losses, rotated views, consistency)"}
