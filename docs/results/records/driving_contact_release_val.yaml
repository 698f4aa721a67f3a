# The ground-contact stop of experiment=driving_contact at threshold 0.5 with its release (after 20 planning ticks
# standing held by the stop, 4 ticks without it: 'uad_stop_release={hold_ticks:20,creep_ticks:4}'), the same
# checkpoints (seeds 1-3, 2026-12-25, the 2-core AMD EPYC) on routes=val, beside the stop without it and the prior.
# python scripts/records_table.py docs/results/records/driving_contact_release_val.yaml
rows:
  - name: "UAD, driving_contact, stop at 0.5 with its release"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_seed1_val_p0.5_release.json, docs/results/records/closed_loop/driving_contact_seed2_val_p0.5_release.json, docs/results/records/closed_loop/driving_contact_seed3_val_p0.5_release.json]
  - name: "UAD, driving_contact, stop at 0.5"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_seed1_val_p0.5.json, docs/results/records/closed_loop/driving_contact_seed2_val_p0.5.json, docs/results/records/closed_loop/driving_contact_seed3_val_p0.5.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_contact_seed1_val_p0.3.json, docs/results/records/closed_loop/driving_contact_seed2_val_p0.3.json, docs/results/records/closed_loop/driving_contact_seed3_val_p0.3.json]
compare:
  - {a: "UAD, driving_contact, stop at 0.5 with its release", b: "UAD, driving_contact, stop at 0.5"}
  - {a: "UAD, driving_contact, stop at 0.5 with its release", b: "Target-point MLP, same data, the run's seed (its prior)"}
