# Open loop (NoAvg, L2 in m, collision in %) of experiment=driving_path at 128x224 and at 64x112 (seeds 1-3, both
# trained 2026-12-24 on one host), val split, from each run's train record, beside their prior (the target-point MLP
# fitted on the same data with the run's seed: the same weights in both runs of a seed). Whole split and the braking samples.
# python scripts/records_table.py docs/results/records/driving_path224_open_loop.yaml
kind: open_loop
columns: [l2_avg, col_avg]
rows:
  - name: "val: UAD, driving_path at 128x224"
    records: [docs/results/records/train/driving_path224_seed1.json, docs/results/records/train/driving_path224_seed2.json, docs/results/records/train/driving_path224_seed3.json]
  - name: "val: UAD, driving_path at 64x112"
    records: [docs/results/records/train/driving_path_seed1.json, docs/results/records/train/driving_path_seed2.json, docs/results/records/train/driving_path_seed3.json]
  - name: "val: their prior, target-point MLP"
    metrics: eval/same_input_baseline/noavg
    records: [docs/results/records/train/driving_path224_seed1.json, docs/results/records/train/driving_path224_seed2.json, docs/results/records/train/driving_path224_seed3.json]
  - name: "val braking: UAD, driving_path at 128x224"
    metrics: eval/braking/noavg
    records: [docs/results/records/train/driving_path224_seed1.json, docs/results/records/train/driving_path224_seed2.json, docs/results/records/train/driving_path224_seed3.json]
  - name: "val braking: UAD, driving_path at 64x112"
    metrics: eval/braking/noavg
    records: [docs/results/records/train/driving_path_seed1.json, docs/results/records/train/driving_path_seed2.json, docs/results/records/train/driving_path_seed3.json]
  - name: "val braking: their prior"
    metrics: eval/same_input_baseline/braking/noavg
    records: [docs/results/records/train/driving_path224_seed1.json, docs/results/records/train/driving_path224_seed2.json, docs/results/records/train/driving_path224_seed3.json]
