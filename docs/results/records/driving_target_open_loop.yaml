# Open loop (NoAvg, L2 in m, collision in %) of the final driving recipe, training seeds 1-3: val from
# each run's train record (the best checkpoint on the 320 val samples), test from `eval.py split=test`
# on that checkpoint (320 samples of a town no fit saw), beside the target-point MLP those records
# carry (the baseline that reads the same non-camera inputs, fitted on the same data).
# python scripts/records_table.py docs/results/records/driving_target_open_loop.yaml
kind: open_loop
columns: [l2_avg, col_avg]
rows:
  - name: "val: UAD, driving_target + target-point prior"
    records: [docs/results/records/train/driving_target_prior_seed1.json, docs/results/records/train/driving_target_prior_seed2.json, docs/results/records/train/driving_target_prior_seed3.json]
  - name: "val: Target-point MLP (same inputs, same data)"
    metrics: eval/same_input_baseline/noavg
    records: [docs/results/records/train/driving_target_prior_seed1.json, docs/results/records/train/driving_target_prior_seed2.json, docs/results/records/train/driving_target_prior_seed3.json]
  - name: "test: UAD, driving_target + target-point prior"
    metrics: noavg
    records: [docs/results/records/eval/driving_target_prior_seed1_test.json, docs/results/records/eval/driving_target_prior_seed2_test.json, docs/results/records/eval/driving_target_prior_seed3_test.json]
  - name: "test: Target-point MLP (same inputs, same data)"
    metrics: same_input_baseline/noavg
    records: [docs/results/records/eval/driving_target_prior_seed1_test.json, docs/results/records/eval/driving_target_prior_seed2_test.json, docs/results/records/eval/driving_target_prior_seed3_test.json]
