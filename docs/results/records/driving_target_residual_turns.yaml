# Junction passages scored one by one (uad.closed_loop.junctions) for the residual-weighted recipe at
# training seeds 1-3, one row per route set (the drives of driving_target_residual_{val,default,long}.yaml).
# python scripts/records_table.py docs/results/records/driving_target_residual_turns.yaml
rows:
  - name: "UAD, + residual-weighted imitation, routes=val"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_rw1_seed1_val.json, docs/results/records/closed_loop/driving_target_rw1_seed2_val.json, docs/results/records/closed_loop/driving_target_rw1_seed3_val.json]
  - name: "UAD, + residual-weighted imitation, routes=default"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_rw1_seed1_default.json, docs/results/records/closed_loop/driving_target_rw1_seed2_default.json, docs/results/records/closed_loop/driving_target_rw1_seed3_default.json]
  - name: "UAD, + residual-weighted imitation, routes=long"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_rw1_seed1_long.json, docs/results/records/closed_loop/driving_target_rw1_seed2_long.json, docs/results/records/closed_loop/driving_target_rw1_seed3_long.json]
