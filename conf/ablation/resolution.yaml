# @package _global_
# Backbones, image sizes and BEV resolutions — 3 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=resolution trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   none: the rows are the paper's models (renders 640x360 / 1600x900 on the CPU); the command
#              python train.py -m ablation=resolution experiment=synthetic runs but takes hours per job
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Rows select the paper's models (uad_tiny; uad_base with R50; uad_base): paper scale only.
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-resolution-<experiment>/multiruns/<time>/<job number>
run_name: ablation-resolution-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-resolution-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/resolution: r50_640x360,r50_1600x900,r101_1600x900
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
