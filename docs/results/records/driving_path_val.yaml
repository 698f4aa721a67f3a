# experiment=driving_path retrained at seeds 1-3 on 2026-12-24 and driven again on routes=val, beside the first
# training of the same recipe and seeds (2026-12-22/23, another host: the runs the rule selected on), the braking
# mode at seeds 1-2 (trained on the 2026-12-24 host) and constant velocity.
# python scripts/records_table.py docs/results/records/driving_path_val.yaml
rows:
  - name: "UAD, driving_path (2026-12-24)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path_seed1_val.json, docs/results/records/closed_loop/driving_path_seed2_val.json, docs/results/records/closed_loop/driving_path_seed3_val.json]
  - name: "UAD, + path read (2026-12-22/23, another host)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_path_seed1_val.json, docs/results/records/closed_loop/driving_target_path_seed2_val.json, docs/results/records/closed_loop/driving_target_path_seed3_val.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json]
compare:
  - {a: "UAD, driving_path (2026-12-24)", b: "UAD, + path read (2026-12-22/23, another host)"}
  - {a: "UAD, driving_path (2026-12-24)", b: "Constant velocity"}
