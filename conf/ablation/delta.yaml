# @package _global_
# Ablation on the direction threshold — 5 rows, one sweep job each.
# paper scale: python train.py -m ablation=delta trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=delta experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b)
# Direction-label threshold delta in metres.
defaults:
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-delta-<experiment>/multiruns/<time>/<job number>
run_name: ablation-delta-${hydra:runtime.choices.experiment}

# every table's base is the paper's full method, also at CPU scale (experiment=synthetic
# turns the direction-aware views off for `make train`); rows that ablate them set their own
model:
  augment:
    rotations: [90, 180, 270]

hydra:
  sweeper:
    params:
      +rows/delta: delta_0_5,delta_0_8,delta_1_2,delta_1_5,delta_2_0
