# The final recipe with imitation weighted by the prior's residual (model.planner.prior_residual_weight=1.0)
# at training seeds 1-3 on routes=long, beside the recipe without it (the step before), the target-point
# MLP fitted on the same data with each run's seed (each run's own frozen prior) and constant velocity.
# python scripts/records_table.py docs/results/records/driving_target_residual_long.yaml
rows:
  - name: "UAD, + residual-weighted imitation"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_rw1_seed1_long.json, docs/results/records/closed_loop/driving_target_rw1_seed2_long.json, docs/results/records/closed_loop/driving_target_rw1_seed3_long.json]
  - name: "UAD, driving_target + target-point prior"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_prior_seed1_long.json, docs/results/records/closed_loop/driving_target_prior_seed2_long.json, docs/results/records/closed_loop/driving_target_prior_seed3_long.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_target_prior_seed1_long_prior_mlp.json, docs/results/records/closed_loop/driving_target_prior_seed2_long.json, docs/results/records/closed_loop/driving_target_prior_seed3_long.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json]
compare:
  - {a: "UAD, + residual-weighted imitation", b: "UAD, driving_target + target-point prior"}
  - {a: "UAD, + residual-weighted imitation", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, + residual-weighted imitation", b: "Constant velocity"}
