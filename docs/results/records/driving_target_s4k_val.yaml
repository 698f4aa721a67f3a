# The residual-weighted recipe trained 4,000 steps instead of 2,200 (trainer.max_steps=4000: 8,000 sample
# draws, the cosine stretched over them) at training seeds 1-2 on routes=val, beside the 2,200-step recipe
# (the step before), its frozen prior (the target-point MLP fitted on the same data with each run's seed)
# and constant velocity.
# python scripts/records_table.py docs/results/records/driving_target_s4k_val.yaml
rows:
  - name: "UAD, + 4,000 steps"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_s4k_seed1_val.json, docs/results/records/closed_loop/driving_target_s4k_seed2_val.json]
  - name: "UAD, + residual-weighted imitation"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_rw1_seed1_val.json, docs/results/records/closed_loop/driving_target_rw1_seed2_val.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_target_prior_seed1_val_prior_mlp.json, docs/results/records/closed_loop/driving_target_prior_seed2_val.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json]
compare:
  - {a: "UAD, + 4,000 steps", b: "UAD, + residual-weighted imitation"}
  - {a: "UAD, + 4,000 steps", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, + 4,000 steps", b: "Constant velocity"}
