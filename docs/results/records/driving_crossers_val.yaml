# experiment=driving_crossers (driving_path with three more pedestrians crossing the ego's route in every train scene
# and recovery drive; the pre-registered lever of docs/closed_loop.md, "More pedestrians crossing in the training
# data"), seeds 1-3 trained 2026-12-25 on the 2-core AMD EPYC (cpu family 26, model 2), on routes=val beside its own
# prior (the target-point MLP fitted on the same data with the run's seed, driven in the same call; at seed 1 in a
# call of its own, *_val_prior.json: the first call fitted it without the crossers, fixed since), experiment=
# driving_path trained on the same host on 2026-12-24, and constant velocity.
# python scripts/records_table.py docs/results/records/driving_crossers_val.yaml
rows:
  - name: "UAD, driving_crossers"
    agent: uad
    records: [docs/results/records/closed_loop/driving_crossers_seed1_val.json, docs/results/records/closed_loop/driving_crossers_seed2_val.json, docs/results/records/closed_loop/driving_crossers_seed3_val.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_crossers_seed1_val_prior.json, docs/results/records/closed_loop/driving_crossers_seed2_val.json, docs/results/records/closed_loop/driving_crossers_seed3_val.json]
  - name: "UAD, driving_path"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path_seed1_val.json, docs/results/records/closed_loop/driving_path_seed2_val.json, docs/results/records/closed_loop/driving_path_seed3_val.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json, docs/results/records/closed_loop/val_constant_velocity.json]
compare:
  - {a: "UAD, driving_crossers", b: "UAD, driving_path"}
  - {a: "UAD, driving_crossers", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_crossers", b: "Constant velocity"}
