# Multi-GPU DDP: `trainer=ddp trainer.devices=8`. Every rank of a (multirun) job shares one run dir.
defaults:
  - default
accelerator: gpu
devices: 8
num_nodes: 1
strategy: ddp
sync_batchnorm: false
use_distributed_sampler: true
