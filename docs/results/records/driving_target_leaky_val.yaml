# The residual-weighted recipe with a leaky planner head (model.planner.activation=leaky_relu) at training
# seeds 1-3 on routes=val, beside the recipe with the ReLU head (the step before), its frozen prior (the
# target-point MLP fitted on the same data with each run's seed) and constant velocity.
# python scripts/records_table.py docs/results/records/driving_target_leaky_val.yaml
rows:
  - name: "UAD, + leaky planner head"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_leaky_seed1_val.json, docs/results/records/closed_loop/driving_target_leaky_seed2_val.json, docs/results/records/closed_loop/driving_target_leaky_seed3_val.json]
  - name: "UAD, + residual-weighted imitation"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_rw1_seed1_val.json, docs/results/records/closed_loop/driving_target_rw1_seed2_val.json, docs/results/records/closed_loop/driving_target_rw1_seed3_val.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_target_prior_seed1_val_prior_mlp.json, docs/results/records/closed_loop/driving_target_prior_seed2_val.json, docs/results/records/closed_loop/driving_target_prior_seed3_val.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json]
compare:
  - {a: "UAD, + leaky planner head", b: "UAD, + residual-weighted imitation"}
  - {a: "UAD, + leaky planner head", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, + leaky planner head", b: "Constant velocity"}
