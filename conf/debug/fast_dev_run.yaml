# @package _global_
# One train and one val batch, no checkpoints or loggers written: `python train.py debug=fast_dev_run`.
trainer:
  fast_dev_run: true
  max_epochs: 1
  enable_progress_bar: false
evaluate: false
baseline: false
logger: null
data:
  num_workers: 0
