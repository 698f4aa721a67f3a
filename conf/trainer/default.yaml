# Lightning Trainer; every field is a Trainer argument.
_target_: lightning.pytorch.trainer.Trainer
default_root_dir: ${paths.output_dir}
# null: max_time and max_steps may stop the fit inside the first epoch
min_epochs: null
max_epochs: 24
max_steps: -1
# wall-clock limit of the fit, DD:HH:MM:SS (null = none)
max_time: null
accelerator: auto
devices: 1
precision: 32-true
# gradient clipping by global norm (UniAD / BEVFormer: max_norm 35)
gradient_clip_val: 35.0
gradient_clip_algorithm: norm
check_val_every_n_epoch: 1
log_every_n_steps: 10
num_sanity_val_steps: 0
deterministic: false
enable_progress_bar: true
accumulate_grad_batches: 1
# null = the whole split; an int is a number of batches, a float a fraction
limit_train_batches: null
limit_val_batches: null
limit_test_batches: null
val_check_interval: null
fast_dev_run: false
overfit_batches: 0.0
profiler: null
