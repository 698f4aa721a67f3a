# @package _global_
# Ablation on the 3D detection head (Tab. 8) — 2 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=detection_head trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=detection_head experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Row 2 adds a CenterPoint-style 3D detection head on F_b (model.detection_head.enabled): it trains
# with the GT 3D boxes (gt_boxes_3d), the one row of any table that uses 3D manual labels.
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-detection_head-<experiment>/multiruns/<time>/<job number>
run_name: ablation-detection_head-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-detection_head-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/detection_head: none,head
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
