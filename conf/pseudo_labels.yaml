# Cache an ROI detector's raw output over one split (a Lightning predict job, sharded and resumable):
#   python scripts/pseudo_labels.py data=nuscenes detector=grounding_dino split=train detector.model=/weights/gdino
#   ... trainer=ddp trainer.devices=8          (one shard stream per GPU; -m hydra/launcher=slurm for nodes)
defaults:
  - data: synthetic
  - detector: grounding_dino
  - trainer: default
  - paths: default
  - hydra: default
  - optional local: default
  - _self_

task_name: pseudo_labels
run_name: ${hydra:runtime.choices.detector}
# the dataset is built with labeler=None: the data config's `labeler: ${labels}` resolves to null
labels: null
# the data configs read ${model.image_size}: the detector sees images of this [H, W]; boxes are cached
# normalised, so a cache made at full resolution serves any training resolution
model:
  image_size: [900, 1600]
data:
  dataset:
    queue_length: 1 # the detector sees the current frame only: no history frames are read
# which split of the data source to run over (train | val | test)
split: train
# where the cache lives; one directory per detector config (a second config is refused there)
cache_dir: ${paths.data_dir}/cache/roi/${hydra:runtime.choices.data}-${hydra:runtime.choices.detector}
# process only the first N samples of the split (null = all); a later run resumes after them
limit: null
# independent jobs (other allocations, other clusters) split the samples: this job takes every
# `parts`-th sample from index `part`; their caches then merge (merge=[...]) or share one cache_dir
part: 0
parts: 1
# samples per detector forward and device (each brings all its cameras: batch_size * Ncam images)
batch_size: 2
# DataLoader workers per device (image decoding and resizing)
num_workers: 2
# a rank commits its buffer as a shard once it holds this many samples (whole batches, so maybe a few
# more): a killed job loses fewer than this per rank, and it sets the file count of the cache
shard_size: 256
# seconds between progress lines (samples/s, images/s, ETA)
progress_every_s: 10
# [dir, ...]: merge these caches' shards into cache_dir instead of running the detector
merge: null
seed: 42  # the data config's shuffling seed reads it
trainer:
  logger: false
  enable_checkpointing: false
  enable_progress_bar: false # the job prints its own progress lines
  enable_model_summary: false
  precision: 32-true # keep: the detector's dtype (detector.dtype) decides, and it is in the cache version
