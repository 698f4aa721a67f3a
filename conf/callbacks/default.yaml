model_checkpoint:
  _target_: lightning.pytorch.callbacks.ModelCheckpoint
  dirpath: ${paths.output_dir}/checkpoints
  filename: "epoch{epoch:03d}-step{step:06d}"
  auto_insert_metric_name: false
  # best by validation L2 (UniAD / NoAvg protocol, average over 1/2/3 s), plus last for resuming
  monitor: val/noavg/l2_avg
  mode: min
  save_top_k: 1
  save_last: true
learning_rate_monitor:
  _target_: lightning.pytorch.callbacks.LearningRateMonitor
  logging_interval: step
rich_progress_bar:
  _target_: lightning.pytorch.callbacks.RichProgressBar
visualization:
  _target_: uad.callbacks.visualization.VisualizationCallback
  # log one figure every N validation batches (first batch of each validation epoch included)
  every_n_val_batches: 50
  max_figures_per_epoch: 2
train_terms:
  _target_: uad.callbacks.train_terms.TrainTermsSummary
  # mean of every train/* term over the last N steps (make_tables prints L_drm from it)
  path: ${paths.output_dir}/train_terms.json
  last_n: 50
