# @package _global_
# Ablation on the dreaming decoder (Tab. 4) — 4 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=dreaming trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=dreaming experiment=synthetic
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Circular update x dreaming loss (model.decoder.circular_update, model.loss.drm).
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-dreaming-<experiment>/multiruns/<time>/<job number>
run_name: ablation-dreaming-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-dreaming-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/dreaming: none,circular,dreaming_loss,both
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
