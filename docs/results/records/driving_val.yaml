# The driving recipe on the validation routes (routes=val, town seed 6006, 10 x 250 m), seed 1.
# python scripts/records_table.py docs/results/records/driving_val.yaml
rows:
  - name: "Expert (privileged)"
    record: docs/results/records/closed_loop/val_expert_mean_trajectory.json
    agent: expert
  - name: "UAD, experiment=driving (2200 steps), seed 1"
    record: docs/results/records/closed_loop/driving_2200_seed1_val_uad.json
    agent: uad
  - name: "the same checkpoint, sim.controller.stop_speed=0.1"
    record: docs/results/records/closed_loop/driving_2200_seed1_val_uad_stop_speed_0_1.json
    agent: uad
  - name: "UAD, experiment=driving trainer.max_steps=4400, seed 1"
    record: docs/results/records/closed_loop/driving_4400_seed1_val_uad.json
    agent: uad
  - name: "Ego-state MLP, fitted on that run's training data"
    record: docs/results/records/closed_loop/driving_2200_seed1_val_same_data_baselines.json
    agent: ego_state_mlp
  - name: "Ego-motion MLP, fitted on that run's training data"
    record: docs/results/records/closed_loop/driving_2200_seed1_val_same_data_baselines.json
    agent: ego_motion_mlp
  - name: "Constant velocity"
    record: docs/results/records/closed_loop/val_constant_velocity.json
    agent: constant_velocity
  - name: "Mean trajectory"
    record: docs/results/records/closed_loop/val_expert_mean_trajectory.json
    agent: mean_trajectory
