# The path read with the leaky planner head (model.planner.path_read=true model.planner.activation=leaky_relu)
# at training seed 2 on routes=val, beside the path read with the ReLU head and its frozen prior at the same seed.
# python scripts/records_table.py docs/results/records/driving_target_lkpath_val.yaml
rows:
  - name: "UAD, + path read, leaky head"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_lkpath_seed2_val.json]
  - name: "UAD, + path read (ReLU head)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_path_seed2_val.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_target_prior_seed2_val.json]
compare:
  - {a: "UAD, + path read, leaky head", b: "UAD, + path read (ReLU head)"}
  - {a: "UAD, + path read, leaky head", b: "Target-point MLP, same data, the run's seed (its prior)"}
