# @package _global_
# One train and one val batch, nothing written: `python train.py debug=fast_dev_run`.
trainer:
  fast_dev_run: true
  max_epochs: 1
evaluate: false
baseline: false
logger: null
callbacks:
  learning_rate_monitor: null
data:
  num_workers: 0
