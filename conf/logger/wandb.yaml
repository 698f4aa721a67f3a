# Weights & Biases; works offline with WANDB_MODE=offline (runs land in ${paths.output_dir}/wandb).
wandb:
  _target_: lightning.pytorch.loggers.WandbLogger
  save_dir: ${paths.output_dir}
  project: uad
  name: ${run_name}
  # filled from the checkpoint on resume, so the same wandb run continues
  id: null
  resume: allow
  offline: false
  log_model: false
  tags: ${tags}
