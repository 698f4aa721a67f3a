# @package _global_
# Ablation on the partition angle — 6 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=partition_angle trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=partition_angle experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# theta in degrees (K = 360 / theta); FPS measured by make_tables with the latency benchmark.
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-partition_angle-<experiment>/multiruns/<time>/<job number>
run_name: ablation-partition_angle-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-partition_angle-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/partition_angle: theta_1,theta_2,theta_4,theta_8,theta_15,theta_30
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
