# Run directories never collide: microsecond timestamps, and the job number inside a sweep.
# DDP ranks of one job share its directory (uad.ddp_hydra builds the child command).
run:
  dir: ${paths.log_dir}/${task_name}/${run_name}/runs/${now:%Y-%m-%d_%H-%M-%S-%f}
sweep:
  dir: ${paths.log_dir}/${task_name}/${run_name}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  subdir: ${hydra.job.num}
job:
  chdir: false
job_logging:
  root:
    level: INFO
