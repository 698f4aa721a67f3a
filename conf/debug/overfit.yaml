# @package _global_
# Overfit a few batches: the loss must fall far; a check that the model and losses can learn.
trainer:
  overfit_batches: 4
  max_epochs: 150
  check_val_every_n_epoch: 50
  log_every_n_steps: 4
scheduler:
  warmup_steps: 10
evaluate: false
baseline: false
