# experiment=driving_contact trained from scratch (seeds 1-3, 2026-12-25, the 2-core AMD EPYC) on routes=long, once,
# with what the val routes chose: each checkpoint's calibrated stop threshold (0.3 / 0.3 / 0.4) and the release;
# beside its prior (the target-point MLP fitted on the same data with the run's seed, driven in the same call), the
# fine-tuned checkpoints at 0.5 with the release, and constant velocity.
# python scripts/records_table.py docs/results/records/driving_contact_scratch_long.yaml
rows:
  - name: "UAD, driving_contact from scratch, calibrated stop, release"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_scratch_seed1_long_cal_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed2_long_cal_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed3_long_cal_release.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_contact_scratch_seed1_long_cal_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed2_long_cal_release.json, docs/results/records/closed_loop/driving_contact_scratch_seed3_long_cal_release.json]
  - name: "UAD, driving_contact fine-tuned, stop at 0.5, release"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_seed1_long_p0.5_release.json, docs/results/records/closed_loop/driving_contact_seed2_long_p0.5_release.json, docs/results/records/closed_loop/driving_contact_seed3_long_p0.5_release.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json]
compare:
  - {a: "UAD, driving_contact from scratch, calibrated stop, release", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_contact from scratch, calibrated stop, release", b: "UAD, driving_contact fine-tuned, stop at 0.5, release"}
  - {a: "UAD, driving_contact from scratch, calibrated stop, release", b: "Constant velocity"}
