# @package _global_
# Open-loop planning in nuScenes (Tab. 1, our rows); ‡ TemAvg, ⋄ ego status + BEV-Planner collision — 3 rows x 3 seeds, one sweep job each.
# paper scale: python train.py -m ablation=main trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# CPU scale:   python train.py -m ablation=main experiment=synthetic +rows/main=uad,uad_ego
# then:        python scripts/make_tables.py <the multirun dir>   (a subset of rows: +rows/<table>=a,b; seeds: seed=1,2)
# Rows: uad_tiny selects the uad_tiny model (R50, 640x360, BEV 100x100) at any scale; uad is the
# experiment's own model; uad_ego adds ego status. At CPU scale uad_tiny is the paper's UAD-Tiny model
# (far larger than the synthetic one), so the CPU command leaves it out (its cells read 'missing').
defaults:
  - base/full_method   # the paper's full method as the table's base
  - override /experiment: uad_base

# multiruns land in logs/train/ablation-main-<experiment>/multiruns/<time>/<job number>
run_name: ablation-main-${hydra:runtime.choices.experiment}

hydra:
  # the sweeper resolves this before any job runs, when `${hydra:...}` (run_name) cannot resolve yet
  sweep:
    dir: ${paths.log_dir}/${task_name}/ablation-main-${hydra.runtime.choices.experiment}/multiruns/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweeper:
    params:
      +rows/main: uad_tiny,uad,uad_ego
      # seeds of every row (mean ± std and paired intervals over them); seed=1: one run per row, as the paper
      seed: 1,2,3
