# @package _global_
# Lightning's simple profiler over a short run; the report is printed at the end.
trainer:
  profiler: simple
  max_epochs: 1
  limit_train_batches: 20
  limit_val_batches: 5
evaluate: false
baseline: false
