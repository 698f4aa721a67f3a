# experiment=driving_crossers (seeds 1-3, trained 2026-12-25 on the 2-core AMD EPYC, cpu family 26, model 2) driven once
# on routes=long (a test set: never tuned on) beside its own priors (the target-point MLP fitted on the same data with
# each run's seed, driven in the same call), experiment=driving_path (seeds 1-3, trained 2026-12-24 on the same host)
# and constant velocity.
# python scripts/records_table.py docs/results/records/driving_crossers_long.yaml
rows:
  - name: "UAD, driving_crossers"
    agent: uad
    records: [docs/results/records/closed_loop/driving_crossers_seed1_long.json, docs/results/records/closed_loop/driving_crossers_seed2_long.json, docs/results/records/closed_loop/driving_crossers_seed3_long.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_crossers_seed1_long.json, docs/results/records/closed_loop/driving_crossers_seed2_long.json, docs/results/records/closed_loop/driving_crossers_seed3_long.json]
  - name: "UAD, driving_path"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path_seed1_long.json, docs/results/records/closed_loop/driving_path_seed2_long.json, docs/results/records/closed_loop/driving_path_seed3_long.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json]
compare:
  - {a: "UAD, driving_crossers", b: "UAD, driving_path"}
  - {a: "UAD, driving_crossers", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_crossers", b: "Constant velocity"}
