# `make train`'s recipe at training seeds 1-3 (python train.py experiment=synthetic seed=<s>), NoAvg
# Avg L2 (m) and collision (%), mean ± std over the seeds: val from each run's train record, test from
# `eval.py experiment=synthetic ckpt_path=<run dir> split=test seed=<s>`; the baselines are refitted
# with each seed inside each run (the mean trajectory and constant velocity do not depend on it).
# python scripts/records_table.py docs/results/records/make_train_seeds.yaml
kind: open_loop
columns: [l2_avg, col_avg]
rows:
  - name: "val: UAD (ours)"
    metrics: eval/noavg
    records: [docs/results/records/train/make_train_seed1.json, docs/results/records/train/make_train_seed2.json, docs/results/records/train/make_train_seed3.json]
  - name: "val: Ego-state MLP (same inputs)"
    metrics: eval/baseline/ego_state_mlp/noavg
    records: [docs/results/records/train/make_train_seed1.json, docs/results/records/train/make_train_seed2.json, docs/results/records/train/make_train_seed3.json]
  - name: "val: Ego-motion MLP"
    metrics: eval/baseline/ego_motion_mlp/noavg
    records: [docs/results/records/train/make_train_seed1.json, docs/results/records/train/make_train_seed2.json, docs/results/records/train/make_train_seed3.json]
  - name: "val: Constant velocity"
    metrics: eval/baseline/constant_velocity/noavg
    records: [docs/results/records/train/make_train_seed1.json, docs/results/records/train/make_train_seed2.json, docs/results/records/train/make_train_seed3.json]
  - name: "val: Mean trajectory"
    metrics: eval/baseline/mean_trajectory/noavg
    records: [docs/results/records/train/make_train_seed1.json, docs/results/records/train/make_train_seed2.json, docs/results/records/train/make_train_seed3.json]
  - name: "test: UAD (ours)"
    metrics: noavg
    records: [docs/results/records/eval/make_train_seed1_test.json, docs/results/records/eval/make_train_seed2_test.json, docs/results/records/eval/make_train_seed3_test.json]
  - name: "test: Ego-state MLP (same inputs)"
    metrics: baseline/ego_state_mlp/noavg
    records: [docs/results/records/eval/make_train_seed1_test.json, docs/results/records/eval/make_train_seed2_test.json, docs/results/records/eval/make_train_seed3_test.json]
  - name: "test: Ego-motion MLP"
    metrics: baseline/ego_motion_mlp/noavg
    records: [docs/results/records/eval/make_train_seed1_test.json, docs/results/records/eval/make_train_seed2_test.json, docs/results/records/eval/make_train_seed3_test.json]
  - name: "test: Constant velocity"
    metrics: baseline/constant_velocity/noavg
    records: [docs/results/records/eval/make_train_seed1_test.json, docs/results/records/eval/make_train_seed2_test.json, docs/results/records/eval/make_train_seed3_test.json]
  - name: "test: Mean trajectory"
    metrics: baseline/mean_trajectory/noavg
    records: [docs/results/records/eval/make_train_seed1_test.json, docs/results/records/eval/make_train_seed2_test.json, docs/results/records/eval/make_train_seed3_test.json]
