# Run directories never collide: microsecond timestamps, and the job number inside a sweep.
# DDP ranks of one job share its directory (uad.ddp_hydra builds the child command).
run:
  dir: ${paths.log_dir}/${task_name}/${run_name}/runs/${now:%Y-%m-%d_%H-%M-%S-%f}
sweep:
  dir: ${paths.log_dir}/${task_name}/${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}  # not run_name: its ${hydra:...} resolves only inside a job
  subdir: ${hydra.job.num}
job:
  chdir: false
job_logging:
  root:
    level: INFO
