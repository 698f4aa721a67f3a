# Open loop (NoAvg, L2 in m, collision in %) of experiment=driving_contact trained from scratch (seeds 1-3,
# 2026-12-25, the 2-core AMD EPYC), val split, from each run's train record (its evaluation stops at the config's 0.5,
# not at the calibrated threshold the drives use), beside its prior (the target-point MLP fitted on the same data with
# the run's seed) and driving_crossers (same host). Whole split and the braking samples.
# python scripts/records_table.py docs/results/records/driving_contact_scratch_open_loop.yaml
kind: open_loop
columns: [l2_avg, col_avg]
rows:
  - name: "val: UAD, driving_contact from scratch"
    records: [docs/results/records/train/driving_contact_scratch_seed1.json, docs/results/records/train/driving_contact_scratch_seed2.json, docs/results/records/train/driving_contact_scratch_seed3.json]
  - name: "val: its prior, target-point MLP"
    metrics: eval/same_input_baseline/noavg
    records: [docs/results/records/train/driving_contact_scratch_seed1.json, docs/results/records/train/driving_contact_scratch_seed2.json, docs/results/records/train/driving_contact_scratch_seed3.json]
  - name: "val: UAD, driving_crossers"
    records: [docs/results/records/train/driving_crossers_seed1.json, docs/results/records/train/driving_crossers_seed2.json, docs/results/records/train/driving_crossers_seed3.json]
  - name: "val braking: UAD, driving_contact from scratch"
    metrics: eval/braking/noavg
    records: [docs/results/records/train/driving_contact_scratch_seed1.json, docs/results/records/train/driving_contact_scratch_seed2.json, docs/results/records/train/driving_contact_scratch_seed3.json]
  - name: "val braking: its prior"
    metrics: eval/same_input_baseline/braking/noavg
    records: [docs/results/records/train/driving_contact_scratch_seed1.json, docs/results/records/train/driving_contact_scratch_seed2.json, docs/results/records/train/driving_contact_scratch_seed3.json]
