# @package _global_
# Performance per driving command (Tab. 7); * = without direction-aware learning — 2 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=scenes trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=scenes experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# UAD* (no direction-aware learning) vs UAD, reported per driving command (make_tables --layout command).
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-scenes-<experiment>/multiruns/<time>/<job number>
run_name: ablation-scenes-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-scenes-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/scenes: uad_star,uad
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
