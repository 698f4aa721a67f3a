# @package _global_
# The base of every ablation table: the paper's full method at any scale (the direction-aware views on,
# whatever the experiment says). Rows that ablate a part set their own value.
model:
  augment:
    rotations: [90, 180, 270]
# the full method is a row of almost every table: a job whose resolved config and seed equal a finished
# run's takes its results (uad.run_reuse); reuse.enabled=false trains every job
reuse:
  enabled: true
