# Open loop (NoAvg, L2 in m, collision in %) of experiment=driving_crossers (seeds 1-3, trained 2026-12-25) and
# experiment=driving_path (seeds 1-3, trained 2026-12-24 on the same host), val split (no extra crossers), from each
# run's train record, beside the crossers runs' prior (the target-point MLP fitted on the same data with the run's
# seed). Whole split and the braking samples.
# python scripts/records_table.py docs/results/records/driving_crossers_open_loop.yaml
kind: open_loop
columns: [l2_avg, col_avg]
rows:
  - name: "val: UAD, driving_crossers"
    records: [docs/results/records/train/driving_crossers_seed1.json, docs/results/records/train/driving_crossers_seed2.json, docs/results/records/train/driving_crossers_seed3.json]
  - name: "val: its prior, target-point MLP"
    metrics: eval/same_input_baseline/noavg
    records: [docs/results/records/train/driving_crossers_seed1.json, docs/results/records/train/driving_crossers_seed2.json, docs/results/records/train/driving_crossers_seed3.json]
  - name: "val: UAD, driving_path"
    records: [docs/results/records/train/driving_path_seed1.json, docs/results/records/train/driving_path_seed2.json, docs/results/records/train/driving_path_seed3.json]
  - name: "val braking: UAD, driving_crossers"
    metrics: eval/braking/noavg
    records: [docs/results/records/train/driving_crossers_seed1.json, docs/results/records/train/driving_crossers_seed2.json, docs/results/records/train/driving_crossers_seed3.json]
  - name: "val braking: its prior"
    metrics: eval/same_input_baseline/braking/noavg
    records: [docs/results/records/train/driving_crossers_seed1.json, docs/results/records/train/driving_crossers_seed2.json, docs/results/records/train/driving_crossers_seed3.json]
  - name: "val braking: UAD, driving_path"
    metrics: eval/braking/noavg
    records: [docs/results/records/train/driving_path_seed1.json, docs/results/records/train/driving_path_seed2.json, docs/results/records/train/driving_path_seed3.json]
