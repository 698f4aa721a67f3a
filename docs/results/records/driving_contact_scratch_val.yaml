# experiment=driving_contact trained from scratch (2,200 steps, seeds 1-3, 2026-12-25, the 2-core AMD EPYC:
# train.py experiment=driving_contact seed=<s> hydra.run.dir=logs/driving/contactx_seed<s>), on routes=val with the
# stop's release, at the config's threshold 0.5 and at each checkpoint's calibrated threshold (ground_contact_check.py
# --calibrate 0.05 on the val split: 0.3 / 0.3 / 0.4), pre-registered; beside its prior (the target-point MLP fitted on
# the same data with the run's seed, driven in the call at 0.5) and the fine-tuned checkpoints at 0.5 with the release.
# python scripts/records_table.py docs/results/records/driving_contact_scratch_val.yaml
rows:
  - name: "UAD, driving_contact from scratch, calibrated stop, release"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_scratch_seed1_val_cal_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed2_val_cal_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed3_val_cal_release.json]
  - name: "UAD, driving_contact from scratch, stop at 0.5, release"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_scratch_seed1_val_p0.5_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed2_val_p0.5_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed3_val_p0.5_release.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_contact_scratch_seed1_val_p0.5_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed2_val_p0.5_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed3_val_p0.5_release.json]
  - name: "UAD, driving_contact fine-tuned, stop at 0.5, release"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_seed1_val_p0.5_release.json, docs/results/records/closed_loop/driving_contact_seed2_val_p0.5_release.json, docs/results/records/closed_loop/driving_contact_seed3_val_p0.5_release.json]
compare:
  - {a: "UAD, driving_contact from scratch, calibrated stop, release", b: "UAD, driving_contact from scratch, stop at 0.5, release"}
  - {a: "UAD, driving_contact from scratch, calibrated stop, release", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_contact from scratch, stop at 0.5, release", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_contact from scratch, calibrated stop, release", b: "UAD, driving_contact fine-tuned, stop at 0.5, release"}
