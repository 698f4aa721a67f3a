# DDP simulated on 2 CPU processes (gloo): the same code path as multi-GPU, for tests and laptops.
defaults:
  - default
accelerator: cpu
devices: 2
strategy: ddp
