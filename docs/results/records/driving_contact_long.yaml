# experiment=driving_contact with the stop at the threshold the val routes chose (0.5), seeds 1-3 (2026-12-25, the
# 2-core AMD EPYC), on routes=long once, with and without the stop's release (chosen on val; with it driven a session
# later: seed 3 finished 2026-12-25 05:37, seeds 1-2 at 06:10 and 06:15), beside its prior (the target-point MLP fitted on the same
# data with the run's seed, driven in the call without the release), driving_crossers (its starting checkpoints, same
# host) and constant velocity.
# python scripts/records_table.py docs/results/records/driving_contact_long.yaml
rows:
  - name: "UAD, driving_contact, stop at 0.5 with its release"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_seed1_long_p0.5_release.json, docs/results/records/closed_loop/driving_contact_seed2_long_p0.5_release.json, docs/results/records/closed_loop/driving_contact_seed3_long_p0.5_release.json]
  - name: "UAD, driving_contact, stop at 0.5"
    agent: uad
    records: [docs/results/records/closed_loop/driving_contact_seed1_long_p0.5.json, docs/results/records/closed_loop/driving_contact_seed2_long_p0.5.json, docs/results/records/closed_loop/driving_contact_seed3_long_p0.5.json]
  - name: "Target-point MLP, same data, the run's seed (its prior)"
    agent: target_point_mlp
    records: [docs/results/records/closed_loop/driving_contact_seed1_long_p0.5.json, docs/results/records/closed_loop/driving_contact_seed2_long_p0.5.json, docs/results/records/closed_loop/driving_contact_seed3_long_p0.5.json]
  - name: "UAD, driving_crossers"
    agent: uad
    records: [docs/results/records/closed_loop/driving_crossers_seed1_long.json, docs/results/records/closed_loop/driving_crossers_seed2_long.json, docs/results/records/closed_loop/driving_crossers_seed3_long.json]
  - name: "Constant velocity"
    agent: constant_velocity
    records: [docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json, docs/results/records/closed_loop/driving_2200_seed1_long.json]
compare:
  - {a: "UAD, driving_contact, stop at 0.5 with its release", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_contact, stop at 0.5 with its release", b: "UAD, driving_contact, stop at 0.5"}
  - {a: "UAD, driving_contact, stop at 0.5 with its release", b: "Constant velocity"}
  - {a: "UAD, driving_contact, stop at 0.5", b: "Target-point MLP, same data, the run's seed (its prior)"}
  - {a: "UAD, driving_contact, stop at 0.5", b: "UAD, driving_crossers"}
  - {a: "UAD, driving_contact, stop at 0.5", b: "Constant velocity"}
