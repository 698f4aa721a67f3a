# @package _global_
# Ablation on the loss functions (Tab. 3) — 6 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=losses trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=losses experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Rows 2-5 are L_imi plus one term; weights as in Eq. 7 (2.0, 0.1, 1.0, 2.0, 1.0), 0 disables a term.
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-losses-<experiment>/multiruns/<time>/<job number>
run_name: ablation-losses-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-losses-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/losses: imi,spat,drm,dir,cons,all
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
