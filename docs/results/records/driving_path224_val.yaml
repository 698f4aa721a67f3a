# experiment=driving_path with model.image_size=[128,224] (the pre-registered lever of docs/closed_loop.md, "How large
# a pedestrian is to the cameras"), seeds 1-3 trained 2026-12-24 on the 2-core AMD EPYC (cpu family 26, model 2), on
# routes=val beside experiment=driving_path at 64x112 trained on the same host the same day, and constant velocity.
# python scripts/records_table.py docs/results/records/driving_path224_val.yaml
rows:
  - name: "UAD, driving_path at 128x224"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path224_seed1_val.json, docs/results/records/closed_loop/driving_path224_seed2_val.json, docs/results/records/closed_loop/driving_path224_seed3_val.json]
  - name: "UAD, driving_path at 64x112"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path_seed1_val.json, docs/results/records/closed_loop/driving_path_seed2_val.json, docs/results/records/closed_loop/driving_path_seed3_val.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json]
compare:
  - {a: "UAD, driving_path at 128x224", b: "UAD, driving_path at 64x112"}
  - {a: "UAD, driving_path at 128x224", b: "Constant velocity"}
