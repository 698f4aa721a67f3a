# @package _global_
# Ablation on 2D object boxes in pretext label generation — 4 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=gt_boxes trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=gt_boxes experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Pseudo = the experiment's detector (cached GroundingDINO / simulated); GT = detector=gt2d.
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-gt_boxes-<experiment>/multiruns/<time>/<job number>
run_name: ablation-gt_boxes-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-gt_boxes-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/gt_boxes: r50_pseudo,r50_gt,r101_pseudo,r101_gt
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
