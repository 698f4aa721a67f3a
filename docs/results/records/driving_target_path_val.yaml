# The residual-weighted recipe with the plan head reading F_b at the prior plan's waypoints
# (model.planner.path_read=true, 2,200 steps) at training seeds 1-3 on routes=val, beside the recipe without
# it (the step before), its frozen prior (the target-point MLP fitted on the same data with each run's seed)
# and constant velocity.
# python scripts/records_table.py docs/results/records/driving_target_path_val.yaml
rows:
  - name: "UAD, + path read (F_b at the prior's waypoints)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_path_seed1_val.json, docs/results/records/closed_loop/driving_target_path_seed2_val.json, docs/results/records/closed_loop/driving_target_path_seed3_val.json]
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
  - {a: "UAD, + path read (F_b at the prior's waypoints)", b: "UAD, + residual-weighted imitation"}
  - {a: "UAD, + path read (F_b at the prior's waypoints)", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, + path read (F_b at the prior's waypoints)", b: "Constant velocity"}
