# `make train`'s recipe (python train.py experiment=synthetic, seed 42 as `make train` runs it), NoAvg,
# L2 in m, collision in %: val (320 samples) from the run's train record, beside the four planners that
# read no camera, fitted in the same run; test (320 samples of a town no fit saw) from
# `eval.py experiment=synthetic ckpt_path=<run dir> split=test seed=42`.
# python scripts/records_table.py docs/results/records/make_train_seed42.yaml
kind: open_loop
rows:
  - name: "val: UAD (ours)"
    metrics: eval/noavg
    records: [docs/results/records/train/make_train_seed42.json]
  - name: "val: Ego-state MLP (same inputs)"
    metrics: eval/baseline/ego_state_mlp/noavg
    records: [docs/results/records/train/make_train_seed42.json]
  - name: "val: Ego-motion MLP"
    metrics: eval/baseline/ego_motion_mlp/noavg
    records: [docs/results/records/train/make_train_seed42.json]
  - name: "val: Constant velocity"
    metrics: eval/baseline/constant_velocity/noavg
    records: [docs/results/records/train/make_train_seed42.json]
  - name: "val: Mean trajectory"
    metrics: eval/baseline/mean_trajectory/noavg
    records: [docs/results/records/train/make_train_seed42.json]
  - name: "test: UAD (ours)"
    metrics: noavg
    records: [docs/results/records/eval/make_train_seed42_test.json]
  - name: "test: Ego-state MLP (same inputs)"
    metrics: baseline/ego_state_mlp/noavg
    records: [docs/results/records/eval/make_train_seed42_test.json]
  - name: "test: Ego-motion MLP"
    metrics: baseline/ego_motion_mlp/noavg
    records: [docs/results/records/eval/make_train_seed42_test.json]
  - name: "test: Constant velocity"
    metrics: baseline/constant_velocity/noavg
    records: [docs/results/records/eval/make_train_seed42_test.json]
  - name: "test: Mean trajectory"
    metrics: baseline/mean_trajectory/noavg
    records: [docs/results/records/eval/make_train_seed42_test.json]
