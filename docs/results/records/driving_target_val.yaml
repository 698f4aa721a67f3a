# The driving recipe with the route's target point (experiment=driving_target) on the validation
# routes (routes=val, town seed 6006, 10 x 250 m), seed 1, beside the baselines that read the same.
# python scripts/records_table.py docs/results/records/driving_target_val.yaml
rows:
  - name: "UAD, experiment=driving_target model.planner.prior=target_point_mlp, seed 1"
    record: docs/results/records/closed_loop/driving_target_prior_seed1_val_uad.json
    agent: uad
  - name: "UAD, experiment=driving_target, seed 1"
    record: docs/results/records/closed_loop/driving_target_seed1_val_uad.json
    agent: uad
  - name: "Target-point MLP, fitted on that run's training data"
    record: docs/results/records/closed_loop/driving_target_seed1_val_same_data_baselines.json
    agent: target_point_mlp
  - name: "UAD, experiment=driving (no target point), seed 1"
    record: docs/results/records/closed_loop/driving_2200_seed1_val_uad.json
    agent: uad
  - name: "Ego-state MLP, fitted on the same data"
    record: docs/results/records/closed_loop/driving_target_seed1_val_same_data_baselines.json
    agent: ego_state_mlp
  - name: "Constant velocity"
    record: docs/results/records/closed_loop/val_constant_velocity.json
    agent: constant_velocity
