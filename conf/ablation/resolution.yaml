# @package _global_
# Backbones, image sizes and BEV resolutions — 3 rows, one sweep job each.
# paper scale: python train.py -m ablation=resolution trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=resolution experiment=synthetic
# then:        python scripts/make_tables.py <the printed multirun dir>
# Rows select the paper's models (uad_tiny; uad_base with R50; uad_base): paper scale only.
defaults:
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-resolution-<experiment>/multiruns/<time>/<job number>
run_name: ablation-resolution-${hydra:runtime.choices.experiment}

hydra:
  sweeper:
    params:
      +rows/resolution: r50_640x360,r50_1600x900,r101_1600x900
