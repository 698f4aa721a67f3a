# The braking mode (model.planner.brake_mode=true brake_pos_weight=2.0, on the path-read recipe) at training
# seeds 1-2 on routes=val, beside the path-read recipe (the step before), its frozen prior (the target-point
# MLP fitted on the same data with each run's seed) and constant velocity.
# python scripts/records_table.py docs/results/records/driving_target_brake_val.yaml
rows:
  - name: "UAD, + braking mode (pos. weight 2)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_brake_seed1_val.json, docs/results/records/closed_loop/driving_target_brake_seed2_val.json]
  - name: "UAD, + path read"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_path_seed1_val.json, docs/results/records/closed_loop/driving_target_path_seed2_val.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_target_prior_seed1_val_prior_mlp.json, docs/results/records/closed_loop/driving_target_prior_seed2_val.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json]
compare:
  - {a: "UAD, + braking mode (pos. weight 2)", b: "UAD, + path read"}
  - {a: "UAD, + braking mode (pos. weight 2)", b: "Target-point MLP, same data, the run's seed (its prior)"}
