# The val-selected driving recipe (experiment=driving_path: driving_target + target-point prior, residual-weighted
# imitation, path read), retrained at seeds 1-3 on 2026-12-24 and driven once on routes=long (a test set: never tuned
# on), beside its own priors (the target-point MLP fitted on the same data with each run's seed, on the same host),
# the residual-weighted recipe (the step before, trained 2026-12-22 on another host) and constant velocity.
# python scripts/records_table.py docs/results/records/driving_path_long.yaml
rows:
  - name: "UAD, driving_path (path read)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path_seed1_long.json, docs/results/records/closed_loop/driving_path_seed2_long.json, docs/results/records/closed_loop/driving_path_seed3_long.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_path_seed1_long_prior.json, docs/results/records/closed_loop/driving_path_seed2_long_prior.json, docs/results/records/closed_loop/driving_path_seed3_long_prior.json]
  - name: "UAD, + residual-weighted imitation"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_rw1_seed1_long.json, docs/results/records/closed_loop/driving_target_rw1_seed2_long.json, docs/results/records/closed_loop/driving_target_rw1_seed3_long.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json]
compare:
  - {a: "UAD, driving_path (path read)", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_path (path read)", b: "UAD, + residual-weighted imitation"}
  - {a: "UAD, driving_path (path read)", b: "Constant velocity"}
