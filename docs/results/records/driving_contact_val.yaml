# experiment=driving_contact (driving_crossers fine-tuned 800 steps with the label-free ground-contact head; the
# stop on at drive time, +uad_model.ground_contact.stop_threshold=<p>), seeds 1-3 trained 2026-12-25 on the 2-core
# AMD EPYC (cpu family 26, model 2, stepping 1), the host of the driving_crossers runs; on routes=val at the two
# pre-registered thresholds, beside its own prior (the target-point MLP fitted on the same data with the run's seed,
# driven in the call of threshold 0.3), driving_crossers (its starting checkpoints, same host) and constant velocity.
# python scripts/records_table.py docs/results/records/driving_contact_val.yaml
rows:
  - name: "UAD, driving_contact, stop at 0.3"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_seed1_val_p0.3.json, docs/results/records/closed_loop/driving_contact_seed2_val_p0.3.json, docs/results/records/closed_loop/driving_contact_seed3_val_p0.3.json]
  - name: "UAD, driving_contact, stop at 0.5"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_seed1_val_p0.5.json, docs/results/records/closed_loop/driving_contact_seed2_val_p0.5.json, docs/results/records/closed_loop/driving_contact_seed3_val_p0.5.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_contact_seed1_val_p0.3.json, docs/results/records/closed_loop/driving_contact_seed2_val_p0.3.json, docs/results/records/closed_loop/driving_contact_seed3_val_p0.3.json]
  - name: "UAD, driving_crossers"
    agent: uad
    records: [docs/results/records/closed_loop/driving_crossers_seed1_val.json, docs/results/records/closed_loop/driving_crossers_seed2_val.json, docs/results/records/closed_loop/driving_crossers_seed3_val.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json]
compare:
  - {a: "UAD, driving_contact, stop at 0.3", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_contact, stop at 0.5", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_contact, stop at 0.3", b: "UAD, driving_crossers"}
  - {a: "UAD, driving_contact, stop at 0.5", b: "UAD, driving_crossers"}
  - {a: "UAD, driving_contact, stop at 0.3", b: "Constant velocity"}
