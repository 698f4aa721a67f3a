# @package _global_
# Ablation on backbones and pre-trained weights — 6 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=backbone trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=backbone experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Weights from local files <model.backbone.weights_dir>/<name>_<pretrained>.pth (never downloaded);
# a missing file fails that job and its cell reads 'failed'. pretrained=none trains every stage.
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-backbone-<experiment>/multiruns/<time>/<job number>
run_name: ablation-backbone-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-backbone-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/backbone: r50_none,r50_imagenet,r101_none,r101_imagenet,r101_coco,r101_nuimages
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
