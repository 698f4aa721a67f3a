# SLURM through submitit:
#   python train.py -m hydra/launcher=slurm ablation=losses trainer=ddp trainer.devices=8
# One SLURM task per GPU; Lightning picks up the SLURM environment, so ranks share the job's run dir.
defaults:
  - submitit_slurm
timeout_min: 4320
nodes: ${trainer.num_nodes}
tasks_per_node: ${trainer.devices}
gpus_per_node: ${trainer.devices}
cpus_per_task: 8
mem_gb: 256
partition: null
