# @package _global_
# Ablation on the dreaming decoder (Tab. 4) — 4 rows, one sweep job each.
# paper scale: python train.py -m ablation=dreaming trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=dreaming experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b)
# Circular update x dreaming loss (model.decoder.circular_update, model.loss.drm).
defaults:
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-dreaming-<experiment>/multiruns/<time>/<job number>
run_name: ablation-dreaming-${hydra:runtime.choices.experiment}

# every table's base is the paper's full method, also at CPU scale (experiment=synthetic
# turns the direction-aware views off for `make train`); rows that ablate them set their own
model:
  augment:
    rotations: [90, 180, 270]

hydra:
  sweeper:
    params:
      +rows/dreaming: none,circular,dreaming_loss,both
