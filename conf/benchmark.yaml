# Benchmarks (docs/benchmarks.md): `python scripts/benchmark.py mode=latency model=uad_tiny`
# The groups mirror train.yaml, so every experiment / model / data override of training works here.
defaults:
  - _self_
  - data: synthetic
  - detector: simulated
  - labels: default
  - model: uad_synthetic
  - optimizer: adamw
  - scheduler: warmup_cosine
  - trainer: default
  - paths: default
  - experiment: null
  - optional local: default
  - override hydra/job_logging: none
  - override hydra/hydra_logging: none

task_name: benchmark
mode: latency             # latency | scaling | train | data | detector
name: null                # label of the tables; null = the experiment (else model) config choice
iterations: 5             # timed iterations (train: optimiser steps; data: batches) after warm-up
warmup: 1                 # untimed iterations first (workers start, caches fill, torch.compile runs)
batch_size: 1             # latency / scaling batch (the paper: 1); train / data use data.batch_size
queue: 1                  # frames per latency sample: online inference encodes one frame per step
device: auto              # auto (cuda if available) | cpu | cuda | cuda:1
precision: ${trainer.precision} # 32-true | bf16-mixed | 16-mixed (CUDA only): autocast dtype
threads: null             # torch CPU threads; null = torch's default
thetas: [1, 2, 4, 8, 15, 30] # scaling: partition angles (degrees) at the model's sizes
sizes:                    # scaling: BEV / image sizes at the model's theta ([] = skip)
  - {bev_size: 50, image_size: [128, 224]}
  - {bev_size: 100, image_size: [256, 448]}
workers: [0, 2]           # data: DataLoader worker counts to time
scenes: [cold]            # data: cold (scenes simulated on demand) and / or warm (all pre-simulated)
pseudo_labels:            # detector: the pseudo-labelling detector's images/s (docs/pseudo_labels.md)
  arch: swin-t            # random weights at grounding-dino-tiny's size (swin-t) or the tests' toy (tiny)
  model: null             # a local GroundingDINO weights dir instead of random weights
  image_size: [900, 1600] # camera images as the job hands them over (resized again by the processor)
  cameras: 6              # images per sample
  batches: [1, 2]         # samples per forward
  dtypes: [float32, bfloat16] # autocast dtypes (the detector's `dtype`)
backbone_lr_mult: 0.1     # train: backbone lr ratio, as train.yaml
seed: 42                  # the data config's shuffling seed reads it, as train.yaml
out: benchmark.json       # JSON result file (null = none)

hydra:
  output_subdir: null     # no .hydra/ folder and no run directory: the JSON is the only output
  run:
    dir: .
