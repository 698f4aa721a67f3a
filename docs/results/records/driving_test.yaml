# The driving recipe's seed-1 checkpoint (experiment=driving, 2200 steps) on the reported route sets,
# run once after the val choices: routes=default (town seed 4004, 10 x 250 m) and routes=long (5005, 20 x 400 m).
# python scripts/records_table.py docs/results/records/driving_test.yaml
rows:
  - name: "default: UAD, experiment=driving, seed 1"
    record: docs/results/records/closed_loop/driving_2200_seed1_default.json
    agent: uad
  - name: "default: Constant velocity"
    record: docs/results/records/closed_loop/driving_2200_seed1_default.json
    agent: constant_velocity
  - name: "long: UAD, experiment=driving, seed 1"
    record: docs/results/records/closed_loop/driving_2200_seed1_long.json
    agent: uad
  - name: "long: Constant velocity"
    record: docs/results/records/closed_loop/driving_2200_seed1_long.json
    agent: constant_velocity
