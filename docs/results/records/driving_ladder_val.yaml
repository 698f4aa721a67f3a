# The ladder of the driving recipe on the validation routes (routes=val, town seed 6006, 10 x 250 m),
# training seed 1: each step paired by route with the step before it.
# python scripts/records_table.py docs/results/records/driving_ladder_val.yaml
rows:
  - name: "experiment=driving (clean + 48 recovery drives)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_2200_seed1_val_uad.json]
  - name: "+ on-policy aggregation, round 1"
    agent: uad
    records: [docs/results/records/closed_loop/driving_2200_seed1_val_aggregation_round1.json]
  - name: "+ on-policy aggregation, round 2"
    agent: uad
    records: [docs/results/records/closed_loop/driving_2200_seed1_val_aggregation_round2.json]
  - name: "experiment=driving_target (+ the route's target point)"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_seed1_val_uad.json]
  - name: "+ model.planner.prior=target_point_mlp"
    agent: uad
    records: [docs/results/records/closed_loop/driving_target_prior_seed1_val_uad.json]
  - name: "Target-point MLP (same data, no cameras)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_target_seed1_val_same_data_baselines.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/val_constant_velocity.json]
compare:
  - {a: "+ on-policy aggregation, round 1", b: "experiment=driving (clean + 48 recovery drives)"}
  - {a: "+ on-policy aggregation, round 2", b: "+ on-policy aggregation, round 1"}
  - {a: "experiment=driving_target (+ the route's target point)", b: "experiment=driving (clean + 48 recovery drives)"}
  - {a: "+ model.planner.prior=target_point_mlp", b: "experiment=driving_target (+ the route's target point)"}
  - {a: "+ model.planner.prior=target_point_mlp", b: "Target-point MLP (same data, no cameras)"}
  - {a: "+ model.planner.prior=target_point_mlp", b: "Constant velocity"}
