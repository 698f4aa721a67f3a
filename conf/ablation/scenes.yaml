# @package _global_
# Performance per driving command (Tab. 7); * = without direction-aware learning — 2 rows, one sweep job each.
# paper scale: python train.py -m ablation=scenes trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=scenes experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b)
# UAD* (no direction-aware learning) vs UAD, reported per driving command (make_tables --layout command).
defaults:
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-scenes-<experiment>/multiruns/<time>/<job number>
run_name: ablation-scenes-${hydra:runtime.choices.experiment}

# every table's base is the paper's full method, also at CPU scale (experiment=synthetic
# turns the direction-aware views off for `make train`); rows that ablate them set their own
model:
  augment:
    rotations: [90, 180, 270]

hydra:
  sweeper:
    params:
      +rows/scenes: uad_star,uad
