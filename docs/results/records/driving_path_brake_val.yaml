# The braking mode (model.planner.brake_mode=true, seeds 1-2, trained 2026-12-24) against experiment=driving_path
# retrained on the same host the same day (seeds 1-2) on routes=val: the pairing of docs/results/records/
# driving_target_brake_val.yaml set beside the path read's first training, which ran on another host with other priors.
# python scripts/records_table.py docs/results/records/driving_path_brake_val.yaml
rows:
  - name: "UAD, + braking mode (2026-12-24)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_brake_seed1_val.json, docs/results/records/closed_loop/driving_target_brake_seed2_val.json]
  - name: "UAD, driving_path (2026-12-24)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path_seed1_val.json, docs/results/records/closed_loop/driving_path_seed2_val.json]
compare:
  - {a: "UAD, + braking mode (2026-12-24)", b: "UAD, driving_path (2026-12-24)"}
