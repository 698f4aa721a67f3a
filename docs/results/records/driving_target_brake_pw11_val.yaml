# The braking mode with the braking samples weighted at the label's inverse odds (brake_pos_weight=11.0; the
# label's training share is 8 %) at training seed 2 on routes=val, a diagnostic beside the weight-2 run and
# its frozen prior at the same seed.
# python scripts/records_table.py docs/results/records/driving_target_brake_pw11_val.yaml
rows:
  - name: "UAD, + braking mode (pos. weight 11)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_brake_pw11_seed2_val.json]
  - name: "UAD, + braking mode (pos. weight 2)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_brake_seed2_val.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_target_prior_seed2_val.json]
compare:
  - {a: "UAD, + braking mode (pos. weight 11)", b: "UAD, + braking mode (pos. weight 2)"}
  - {a: "UAD, + braking mode (pos. weight 11)", b: "Target-point MLP, same data, the run's seed (its prior)"}
