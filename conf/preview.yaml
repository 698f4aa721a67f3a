# One rendered sample as a PNG: `python scripts/preview.py data=synthetic out=preview.png [split=val index=0]`
defaults:
  - data: synthetic
  - model: uad_synthetic    # composed only for ${model.image_size}, which the data config follows
  - override hydra/job_logging: none
  - override hydra/hydra_logging: none
  - _self_

labels: null                # set to a PretextLabeler config to also draw the filtered ROIs and BEV mask M
out: preview.png            # output PNG path
split: val                  # train | val | test
index: 153                  # sample index in the split (scene = index // 40, keyframe = index % 40)
bev_range: 40.0             # half-size of the BEV panel (m)

hydra:
  output_subdir: null       # no .hydra/ folder, no run directory: the PNG is the only output
  run:
    dir: .
seed: 42  # the data config's shuffling seed reads it
