# The final driving recipe (experiment=driving_target model.planner.prior=target_point_mlp) at training
# seeds 1-3 on the long routes (routes=long, town seed 5005, 20 x 400 m; reported, never tuned on), beside the target-point MLP fitted on the same data with each run's seed
# (each run's own frozen prior, driven alone) and constant velocity.
# python scripts/records_table.py docs/results/records/driving_target_seeds_long.yaml
rows:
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
  - {a: "UAD, driving_target + target-point prior", b: "Constant velocity"}
  - {a: "UAD, driving_target + target-point prior", b: "Target-point MLP, same data, the run's seed (its prior)"}
