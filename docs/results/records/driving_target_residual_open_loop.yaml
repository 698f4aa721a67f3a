# Open loop (NoAvg, L2 in m, collision in %) of the residual-weighted recipe, training seeds 1-3: val
# from each run's train record, test from `eval.py split=test` on its checkpoint, beside the recipe
# without the weight and the target-point MLP those records carry (same inputs, same data; eval.py fits
# it with seed 42 on every run, so its test row is one MLP, not each run's prior).
# python scripts/records_table.py docs/results/records/driving_target_residual_open_loop.yaml
kind: open_loop
columns: [l2_avg, col_avg]
rows:
  - name: "val: UAD, + residual-weighted imitation"
    records: [docs/results/records/train/driving_target_rw1_seed1.json, docs/results/records/train/driving_target_rw1_seed2.json, docs/results/records/train/driving_target_rw1_seed3.json]
  - name: "val: UAD, driving_target + target-point prior"
    records: [docs/results/records/train/driving_target_prior_seed1.json, docs/results/records/train/driving_target_prior_seed2.json, docs/results/records/train/driving_target_prior_seed3.json]
  - name: "val: Target-point MLP (same inputs, same data)"
    metrics: eval/same_input_baseline/noavg
    records: [docs/results/records/train/driving_target_rw1_seed1.json, docs/results/records/train/driving_target_rw1_seed2.json, docs/results/records/train/driving_target_rw1_seed3.json]
  - name: "test: UAD, + residual-weighted imitation"
    metrics: noavg
    records: [docs/results/records/eval/driving_target_rw1_seed1_test.json, docs/results/records/eval/driving_target_rw1_seed2_test.json, docs/results/records/eval/driving_target_rw1_seed3_test.json]
  - name: "test: UAD, driving_target + target-point prior"
    metrics: noavg
    records: [docs/results/records/eval/driving_target_prior_seed1_test.json, docs/results/records/eval/driving_target_prior_seed2_test.json, docs/results/records/eval/driving_target_prior_seed3_test.json]
  - name: "test: Target-point MLP (same inputs, same data)"
    metrics: same_input_baseline/noavg
    records: [docs/results/records/eval/driving_target_rw1_seed1_test.json, docs/results/records/eval/driving_target_rw1_seed2_test.json, docs/results/records/eval/driving_target_rw1_seed3_test.json]
