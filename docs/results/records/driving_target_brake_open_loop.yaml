# Open loop (NoAvg, L2 in m, collision in %) of the braking mode on val, training seeds 1-2, from each run's
# train record, beside the path-read recipe and the target-point MLP those records carry. Whole val split
# and the braking samples (the expert brakes for an obstacle), where cameras must help.
# python scripts/records_table.py docs/results/records/driving_target_brake_open_loop.yaml
kind: open_loop
columns: [l2_avg, col_avg]
rows:
  - name: "val: UAD, + braking mode (pos. weight 2)"
    records: [docs/results/records/train/driving_target_brake_seed1.json, docs/results/records/train/driving_target_brake_seed2.json]
  - name: "val: UAD, + path read"
    records: [docs/results/records/train/driving_target_path_seed1.json, docs/results/records/train/driving_target_path_seed2.json]
  - name: "val: Target-point MLP (same inputs, same data)"
    metrics: eval/same_input_baseline/noavg
    records: [docs/results/records/train/driving_target_brake_seed1.json, docs/results/records/train/driving_target_brake_seed2.json]
  - name: "val braking: UAD, + braking mode (pos. weight 2)"
    metrics: eval/braking/noavg
    records: [docs/results/records/train/driving_target_brake_seed1.json, docs/results/records/train/driving_target_brake_seed2.json]
  - name: "val braking: UAD, + path read"
    metrics: eval/braking/noavg
    records: [docs/results/records/train/driving_target_path_seed1.json, docs/results/records/train/driving_target_path_seed2.json]
  - name: "val braking: Target-point MLP (same inputs, same data)"
    metrics: eval/same_input_baseline/braking/noavg
    records: [docs/results/records/train/driving_target_brake_seed1.json, docs/results/records/train/driving_target_brake_seed2.json]
