# Open loop (NoAvg, L2 in m, collision in %) of experiment=driving_path retrained at seeds 1-3 on 2026-12-24, val
# split, from each run's train record, beside its own prior (the target-point MLP those records carry) and the
# first training of the same recipe and seeds (2026-12-22/23, another host). Whole split and the braking samples.
# python scripts/records_table.py docs/results/records/driving_path_open_loop.yaml
kind: open_loop
columns: [l2_avg, col_avg]
rows:
  - name: "val: UAD, driving_path (2026-12-24)"
    records: [docs/results/records/train/driving_path_seed1.json, docs/results/records/train/driving_path_seed2.json, docs/results/records/train/driving_path_seed3.json]
  - name: "val: its prior, target-point MLP (2026-12-24)"
    metrics: eval/same_input_baseline/noavg
    records: [docs/results/records/train/driving_path_seed1.json, docs/results/records/train/driving_path_seed2.json, docs/results/records/train/driving_path_seed3.json]
  - name: "val: UAD, + path read (2026-12-22/23, another host)"
    records: [docs/results/records/train/driving_target_path_seed1.json, docs/results/records/train/driving_target_path_seed2.json, docs/results/records/train/driving_target_path_seed3.json]
  - name: "val: its prior (2026-12-22/23, another host)"
    metrics: eval/same_input_baseline/noavg
    records: [docs/results/records/train/driving_target_path_seed1.json, docs/results/records/train/driving_target_path_seed2.json, docs/results/records/train/driving_target_path_seed3.json]
  - name: "val braking: UAD, driving_path (2026-12-24)"
    metrics: eval/braking/noavg
    records: [docs/results/records/train/driving_path_seed1.json, docs/results/records/train/driving_path_seed2.json, docs/results/records/train/driving_path_seed3.json]
  - name: "val braking: its prior (2026-12-24)"
    metrics: eval/same_input_baseline/braking/noavg
    records: [docs/results/records/train/driving_path_seed1.json, docs/results/records/train/driving_path_seed2.json, docs/results/records/train/driving_path_seed3.json]
