# @package _global_
# Ablation on the settings of ROI generation — 6 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=roi trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=roi experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Confidence threshold x prompt words x rule filter of the pretext labeler (labels.*).
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-roi-<experiment>/multiruns/<time>/<job number>
run_name: ablation-roi-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-roi-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/roi: vehicle,vehicle_pedestrian,all_prompts,rule_filter,conf_0_30,conf_0_40
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
