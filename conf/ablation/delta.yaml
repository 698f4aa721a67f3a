# @package _global_
# Ablation on the direction threshold — 5 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=delta trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=delta experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Direction-label threshold delta in metres.
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-delta-<experiment>/multiruns/<time>/<job number>
run_name: ablation-delta-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-delta-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/delta: delta_0_5,delta_0_8,delta_1_2,delta_1_5,delta_2_0
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
