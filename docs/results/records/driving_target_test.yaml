# The target-point recipe with the target-point MLP as plan prior (experiment=driving_target
# model.planner.prior=target_point_mlp), seed 1, on the reported route sets, run once after the val
# choice: routes=default (town seed 4004, 10 x 250 m) and routes=long (5005, 20 x 400 m), beside the
# target-point MLP fitted on the same data and constant velocity (the records of driving_test.yaml).
# python scripts/records_table.py docs/results/records/driving_target_test.yaml
rows:
  - name: "default: UAD, driving_target + target-point prior, seed 1"
    record: docs/results/records/closed_loop/driving_target_prior_seed1_default.json
    agent: uad
  - name: "default: Target-point MLP, same data"
    record: docs/results/records/closed_loop/driving_target_prior_seed1_default.json
    agent: target_point_mlp
  - name: "default: Constant velocity"
    record: docs/results/records/closed_loop/driving_2200_seed1_default.json
    agent: constant_velocity
  - name: "long: UAD, driving_target + target-point prior, seed 1"
    record: docs/results/records/closed_loop/driving_target_prior_seed1_long.json
    agent: uad
  - name: "long: Target-point MLP, same data"
    record: docs/results/records/closed_loop/driving_target_prior_seed1_long.json
    agent: target_point_mlp
  - name: "long: Constant velocity"
    record: docs/results/records/closed_loop/driving_2200_seed1_long.json
    agent: constant_velocity
