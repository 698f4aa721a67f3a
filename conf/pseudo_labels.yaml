# Cache an ROI detector's raw output over one split:
#   python scripts/pseudo_labels.py data=nuscenes detector=grounding_dino split=train detector.model=/weights/gdino
defaults:
  - _self_
  - data: synthetic
  - detector: grounding_dino
  - paths: default
  - hydra: default
  - optional local: default

task_name: pseudo_labels
run_name: ${hydra:runtime.choices.detector}
# the dataset is built with labeler=None: the data config's `labeler: ${labels}` resolves to null
labels: null
# the data configs read ${model.image_size}: the detector sees images of this [H, W]; boxes are cached
# normalised, so a cache made at full resolution serves any training resolution
model:
  image_size: [900, 1600]
# which split of the data source to run over (train | val | test)
split: train
# where the cache lives; one directory per detector config (a second config is refused there)
cache_dir: ${paths.data_dir}/cache/roi/${hydra:runtime.choices.data}-${hydra:runtime.choices.detector}
# process only the first N samples of the split (null = all); a later run resumes after them
limit: null
# samples per detector forward (each brings all its cameras)
batch_size: 2
seed: 42  # the data config's shuffling seed reads it
